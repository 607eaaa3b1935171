--- wagner.rbf: Gaussian radial-basis-function networks (engine/rom/rbf.c, engine/bind/l_rbf.c).
--
--   local net = wagner.rbf.train(X, Y, { method = "ols", centres = 40 })
--   local y = net:eval { 0.3, -1.2 }
--   net:save("lift.rbf.json", { source = "Theodorsen, U* = 4" })
--   local net2, meta = wagner.rbf.load("lift.rbf.json")
--
-- The C core trains and evaluates; this layer adds saving and loading through the exact-double
-- JSON writer (lua/wagner/json.lua). The file is the table RBF:to_table gives plus a
-- `metadata` field (docs/rom-file-format.md).
local core = require "wagner.core"
local json = require "wagner.json"
local files = require "wagner.files"

local M = {}
for k, v in pairs(core.rbf) do if k ~= "check_data" then M[k] = v end end

local RBF = core.RBF

-- RBF:info's count of k-means iterations is `iterations`; the old field name still reads
-- (with one deprecation warning)
local info_c = RBF.info
local INFO_MT = { __index = function(t, k)
  if k == "kmeans_iters" then
    core.deprecated("RBF:info", "kmeans_iters", "iterations")
    return rawget(t, "iterations")
  end
end }
function RBF.info(...)
  return setmetatable(info_c(...), INFO_MT)
end

-- {====================================================================== sweeps

local function fail(fn, fmt, ...) error(fn .. ": " .. string.format(fmt, ...), 3) end

--- wagner.rbf.sweep{fn =, candidates = {...}, fit = function(c) -> net, score = function(net, c)
--   -> row, keep = false, progress = true, label = function(c) -> string} -> rows
-- The one candidate loop of network training (used by wagner.rbf.centre_sweep and
-- wagner.rom.train): for each candidate, fit a network and score it into a row (row.net = the
-- network when keep is true; otherwise the network is closed once scored, unless score kept it
-- by returning row.keep_net = true). A failing fit raises "<fn>: <label>: <message>".
function M.sweep(o)
  local fn = o.fn or "wagner.rbf.sweep"
  local rows = {}
  local tty = o.progress ~= false and core.stderr_isatty()
  local n = #o.candidates
  for i, c in ipairs(o.candidates) do
    if tty then io.stderr:write(string.format("\r%s: %s (%d of %d)", fn, o.label and o.label(c) or "", i, n)) end
    local ok, net = pcall(o.fit, c)
    if not ok then
      if tty then io.stderr:write("\n") end
      local msg = tostring(net)
      if msg:find("interrupted", 1, true) then
        fail(fn, "interrupted after %d of %d networks", i - 1, n)
      end
      error(msg, 0)
    end
    local row = o.score(net, c)
    if o.keep or row.keep_net then row.net = net
    else net:close() end
    row.keep_net = nil
    rows[i] = row
  end
  if tty then io.stderr:write("\r" .. string.rep(" ", 60) .. "\r") end
  return rows
end

local SWEEP_KEYS = { "counts", "method", "Xval", "Yval", "sigma", "sigma_scale", "lambda", "rcond",
  "bias", "normalize", "seed", "max_iter", "kmeans_maxit", "keep", "progress", "sigma_scales" }
local TRAIN_PASS = { "method", "sigma", "sigma_scale", "lambda", "rcond", "bias", "normalize", "seed",
  "max_iter", "kmeans_maxit" }

local function rms_diff(P, Y)
  local e, mx, m, n = 0, 0, Y:nrows(), Y:ncols()
  for j = 1, n do
    for i = 1, m do
      local d = P(i, j) - Y(i, j)
      e, mx = e + d * d, math.max(mx, math.abs(d))
    end
  end
  return math.sqrt(e / (m * n)), mx
end

--- wagner.rbf.centre_sweep(X, Y, opts) -> list of {centres =, train_rms =, val_rms =, val_max =,
-- sigma =, sigma_scale =, rank =, net =}: one network per centre count (and per spread factor
-- of sigma_scales), through wagner.rbf.sweep.
function M.centre_sweep(X, Y, o, extra)
  local fn = "wagner.rbf.centre_sweep"
  if extra ~= nil then fail(fn, "expected at most 3 arguments, got 4") end
  X = core.rbf.check_data(fn, "X", 1, X)
  Y = core.rbf.check_data(fn, "Y", 2, Y)
  if Y:nrows() ~= X:nrows() then fail(fn, "bad argument #2: Y has %d rows, X has %d", Y:nrows(), X:nrows()) end
  if type(o) ~= "table" then
    fail(fn, "bad argument #3: options table {counts = {...}, ...} expected, got %s", o == nil and "nil" or type(o))
  end
  local okk = {}
  for _, k in ipairs(SWEEP_KEYS) do okk[k] = true end
  for k in pairs(o) do
    if not okk[k] then fail(fn, "unknown option '%s' (allowed: %s)", tostring(k), table.concat(SWEEP_KEYS, ", ")) end
  end
  local method = o.method or "kmeans"
  if method == "all" then
    fail(fn, "method \"all\" has one centre per sample; sweep \"random\", \"kmeans\" or \"ols\"")
  end
  local n = X:nrows()
  if type(o.counts) ~= "table" then
    fail(fn, "option 'counts' (a list of centre counts) is needed, got %s", o.counts == nil and "nil" or type(o.counts))
  end
  if #o.counts < 1 then fail(fn, "option 'counts' is empty") end
  for i, c in ipairs(o.counts) do
    if math.type(c) ~= "integer" then
      fail(fn, "counts[%d] must be an integer, got %s", i, type(c) == "number" and "a non-integer number" or type(c))
    end
    if c < 1 or c > n then fail(fn, "counts[%d] = %d; it must be in [1, %d] (the number of samples)", i, c, n) end
  end
  local scales = { false }
  if o.sigma_scales ~= nil then
    if o.sigma_scale ~= nil or o.sigma ~= nil then
      fail(fn, "give 'sigma_scales' or one of 'sigma_scale', 'sigma', not both")
    end
    if type(o.sigma_scales) ~= "table" then fail(fn, "option 'sigma_scales' must be a list of numbers") end
    if #o.sigma_scales < 1 then fail(fn, "option 'sigma_scales' is empty") end
    for k, v in ipairs(o.sigma_scales) do
      if type(v) ~= "number" or not (v > 0) then fail(fn, "sigma_scales[%d] = %s; it must be > 0", k, tostring(v)) end
    end
    scales = o.sigma_scales
  end
  if (o.Xval == nil) ~= (o.Yval == nil) then fail(fn, "give both 'Xval' and 'Yval', or neither") end
  local Xv, Yv
  if o.Xval ~= nil then
    Xv = core.rbf.check_data(fn, "Xval", 0, o.Xval)
    Yv = core.rbf.check_data(fn, "Yval", 0, o.Yval)
    if Xv:ncols() ~= X:ncols() then fail(fn, "option 'Xval' has %d columns, X has %d", Xv:ncols(), X:ncols()) end
    if Yv:ncols() ~= Y:ncols() then fail(fn, "option 'Yval' has %d columns, Y has %d", Yv:ncols(), Y:ncols()) end
    if Yv:nrows() ~= Xv:nrows() then fail(fn, "option 'Yval' has %d rows, 'Xval' has %d", Yv:nrows(), Xv:nrows()) end
  end
  local base = {}
  for _, k in ipairs(TRAIN_PASS) do base[k] = o[k] end
  base.method = method
  local cands = {}
  for _, c in ipairs(o.counts) do
    for _, sc in ipairs(scales) do cands[#cands + 1] = { centres = c, sigma_scale = sc or nil } end
  end
  return M.sweep { fn = fn, candidates = cands, keep = o.keep, progress = o.progress,
    label = function(c) return string.format("%d centres, sigma_scale %.3g", c.centres, c.sigma_scale or o.sigma_scale or 1) end,
    fit = function(c)
      local t = {}
      for k, v in pairs(base) do t[k] = v end
      t.centres, t.sigma_scale = c.centres, c.sigma_scale or base.sigma_scale
      local ok, net = pcall(core.rbf.train, X, Y, t)
      if not ok then
        local msg = tostring(net):gsub("^wagner%.rbf%.train: ", "")
        if msg:find("interrupted", 1, true) then error(msg, 0) end
        -- option errors name the sweep; a core failure names the centre count
        if msg:find("^option '") then error(fn .. ": " .. msg, 0) end
        error(string.format("%s: %d centres: %s", fn, c.centres, msg), 0)
      end
      return net
    end,
    score = function(net, c)
      local i = net:info()
      local row = { centres = c.centres, train_rms = i.train_rms, sigma = i.sigma, rank = i.rank }
      if o.sigma == nil then row.sigma_scale = c.sigma_scale or o.sigma_scale or 1 end
      if Xv then row.val_rms, row.val_max = rms_diff(net:eval_many(Xv), Yv) end
      return row
    end }
end

-- }======================================================================

--- RBF:save(path [, metadata]): writes the network as JSON (format "wagner-rbf", version 1);
-- metadata, a plain table of JSON-able values (strings, numbers, booleans, tables), is stored
-- with it and given back by wagner.rbf.load.
function RBF.save(net, path, metadata)
  local fn = "RBF:save"
  if type(path) ~= "string" then
    error(string.format("%s: bad argument #1: file name (a string) expected, got %s", fn, type(path)), 2)
  end
  if metadata ~= nil and type(metadata) ~= "table" then
    error(string.format("%s: bad argument #2: metadata table expected, got %s", fn, type(metadata)), 2)
  end
  local ok, t = pcall(RBF.to_table, net)
  if not ok then error((tostring(t):gsub("^RBF:to_table", fn)), 2) end
  t.metadata = metadata
  local okj, text = pcall(json.encode, t)
  if not okj then
    error(string.format("%s: cannot encode the metadata: %s", fn, tostring(text)), 2)
  end
  files.write(path, text .. "\n", fn)
end

--- wagner.rbf.load(path) -> net, metadata (the table given to RBF:save, or an empty table).
function M.load(path)
  local fn = "wagner.rbf.load"
  if type(path) ~= "string" then
    error(string.format("%s: bad argument #1: file name (a string) expected, got %s", fn, type(path)), 2)
  end
  local t = files.read_json(path, fn)
  if type(t) ~= "table" or t.format ~= "wagner-rbf" then
    error(string.format("%s: '%s' is not a saved wagner RBF network (format = %s)", fn, path,
      type(t) == "table" and tostring(t.format) or type(t)), 2)
  end
  local okn, net = pcall(core.rbf.from_table, t)
  if not okn then
    error((tostring(net):gsub("^wagner%.rbf%.from_table:", fn .. ": '" .. path .. "':")), 2)
  end
  -- dkjson marks decoded tables with metatables; plain copies save again exactly (json.lua
  -- writes exact digits only in tables without a metatable)
  local meta = json.plain(t.metadata)
  if meta ~= nil and type(meta) ~= "table" then meta = { value = meta } end
  return net, meta or {}
end

return M
