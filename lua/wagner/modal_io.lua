--- Modal models from matrices, CSV files and Nastran OUTPUT4 files: the layout policy.
-- wagner.model.modal, wagner.model.from_csv, wagner.model.from_op4 and wagner.io.op4.write.
--
-- This file decides what the binding used to decide: which matrices make a modal model (M, B,
-- K, the Q(ik) tables; MHH, BHH, KHH, QHH in an OUTPUT4 file), how the per-Mach and per-k tables
-- are laid out (one matrix with the tables side by side or stacked, a list per k, a list per
-- Mach, a table keyed by Mach number, in Mach-major or k-major order), the sorting of Mach keys
-- and of OUTPUT4 names, and the defaults. It hands the C core one spec in canonical form
-- (core.modal_raw.build): every Q table as a block {A, i0, j0} of a matrix, Mach-major, so a
-- file's QHH is never copied. Every value it passes is a plain table it built itself, so no
-- string or matrix the C side keeps comes from a metamethod (issue 13).
local core = require "wagner.core"
local raw = core.modal_raw

local M = {}

local fmt = string.format

local function fail(fn, msg, ...)
  error(fn .. ": " .. fmt(msg, ...), 0)
end

local function is_matrix(v) return core.mat.is_matrix(v) end

-- "unknown option 'x' (allowed: a, b, c)", as wg_checkoptions says it.
local function check_options(fn, opts, allowed, argno)
  if opts == nil then return end
  if type(opts) ~= "table" then
    fail(fn, "bad argument #%d: options table expected, got %s", argno, type(opts))
  end
  local ok = {}
  for _, k in ipairs(allowed) do ok[k] = true end
  for k in pairs(opts) do
    if type(k) ~= "string" or not ok[k] then
      fail(fn, "unknown option '%s' (allowed: %s)", type(k) == "string" and k or type(k),
        table.concat(allowed, ", "))
    end
  end
end

local function check_nargs(fn, max, ...)
  local n = select("#", ...)
  if n > max then fail(fn, "expected at most %d arguments, got %d", max, n) end
end

-- opts[key] among `choices` (the first is the default); returns the string.
local function choice(fn, opts, key, choices)
  local v = opts[key]
  if v == nil then return choices[1] end
  for _, c in ipairs(choices) do
    if v == c then return v end
  end
  local list = {}
  for i, c in ipairs(choices) do list[i] = '"' .. c .. '"' end
  fail(fn, "%s must be one of %s, got %s", key, table.concat(list, ", "),
    type(v) == "string" and '"' .. v .. '"' or type(v))
end

local function optnumber(fn, opts, key, def)
  local v = opts[key]
  if v == nil then return def end
  if type(v) ~= "number" then fail(fn, "option '%s' must be a number, got %s", key, type(v)) end
  if v ~= v then fail(fn, "option '%s' is NaN", key) end
  return v
end

local function optbool(fn, opts, key, def)
  local v = opts[key]
  if v == nil then return def end
  if type(v) ~= "boolean" then fail(fn, "option '%s' must be a boolean, got %s", key, type(v)) end
  return v
end

-- {====================================================================== values

-- A matrix: a wagner.Matrix or a table of rows (converted by wagner.mat.new).
local function get_matrix(fn, v, what)
  if is_matrix(v) then return v end
  if type(v) ~= "table" then
    fail(fn, "%s must be a wagner.Matrix or a table of rows, got %s", what, type(v))
  end
  local ok, A = pcall(core.mat.new, v)
  if not ok then
    local msg = tostring(A)
    local p = msg:find("bad argument #1: ", 1, true)
    if p then msg = msg:sub(p + #"bad argument #1: ") end
    fail(fn, "%s: %s", what, msg)
  end
  return A
end

local function is_scalar(v) return type(v) == "number" or core.is_complex(v) end

-- A matrix or a table of rows (a table whose first element is a table starting with a number).
local function is_matrixlike(v)
  if is_matrix(v) then return true end
  return type(v) == "table" and type(v[1]) == "table" and is_scalar(v[1][1])
end

-- A list whose first element is matrix-like.
local function is_matrixlist(v)
  return type(v) == "table" and not is_matrixlike(v) and is_matrixlike(v[1])
end

-- A table whose keys are exactly 1..#t.
local function is_sequence(t)
  local len, count = rawlen(t), 0
  for k in pairs(t) do
    if math.type(k) ~= "integer" or k < 1 or k > len then return false end
    count = count + 1
  end
  return count == len
end

-- Numbers from a number, a list of numbers or a real vector matrix (a new plain list).
local function get_numbers(fn, v, what)
  if type(v) == "number" then return { v } end
  if is_matrix(v) then
    local m, n = v:size()
    if m ~= 1 and n ~= 1 then fail(fn, "%s must be a vector, got a %dx%d matrix", what, m, n) end
    if v:is_complex() then fail(fn, "%s must be real", what) end
    return v:tolist()
  end
  if type(v) ~= "table" then
    fail(fn, "%s must be a number, a list of numbers or a vector, got %s", what, type(v))
  end
  local n = #v
  if n < 1 then fail(fn, "%s must not be empty", what) end
  local x = {}
  for i = 1, n do
    local e = v[i]
    if type(e) ~= "number" then fail(fn, "%s[%d] must be a number, got %s", what, i, type(e)) end
    x[i] = e
  end
  return x
end

-- Keys and values of a table keyed by Mach number, sorted by Mach.
local function by_mach(fn, q)
  local keys = {}
  for k in pairs(q) do
    if type(k) ~= "number" then fail(fn, "Q: keys must be Mach numbers, got a %s key", type(k)) end
    keys[#keys + 1] = k
  end
  table.sort(keys)
  return keys
end

-- }======================================================================

-- {====================================================================== the canonical spec

-- The options every constructor takes besides the matrices and the table, into spec. n is the
-- model size; spec.zeta may already be set (read from a file).
local function parse_common(fn, opts, spec, n, bref_required)
  spec.g = optnumber(fn, opts, "g", 0.0)
  local bref = opts.bref
  if bref == nil then
    if bref_required then
      fail(fn, "bref (the reference semi-chord of the reduced frequency, m) is required")
    end
  elseif type(bref) ~= "number" then
    fail(fn, "bref must be a number, got %s", type(bref))
  end
  spec.bref = bref
  if spec.zeta == nil and opts.zeta ~= nil then
    spec.zeta = get_numbers(fn, opts.zeta, "zeta")
  end
  if spec.zeta ~= nil and #spec.zeta ~= n then
    fail(fn, "zeta has %d damping ratios, but the model has %d modes", #spec.zeta, n)
  end
  spec.interpolation = choice(fn, opts, "interpolation", { "spline", "linear" })
  spec.mach_interpolation = choice(fn, opts, "mach_interpolation", { "linear", "nearest" })
  spec.extrapolate = optbool(fn, opts, "extrapolate", false)
  spec.symmetry_tol = optnumber(fn, opts, "symmetry_tol", 1e-6)
  if not (spec.symmetry_tol > 0 and spec.symmetry_tol < 1) then
    fail(fn, "symmetry_tol must be in (0, 1), got %g", spec.symmetry_tol)
  end
  local names = opts.names
  if names ~= nil then
    if type(names) ~= "table" then fail(fn, "names must be a list of strings, got %s", type(names)) end
    local len = #names
    if len ~= n then fail(fn, "names has %d entries, but the model has %d modes", len, n) end
    local copy = {} -- a plain list of the strings: the C side keeps pointers into it
    for i = 1, n do
      local s = names[i]
      if type(s) ~= "string" then fail(fn, "names[%d] must be a string, got %s", i, type(s)) end
      copy[i] = s
    end
    spec.names = copy
  end
end

-- Where table t (0-based, counted from `first`) of a layout goes in the Mach-major list:
-- korder = false when positions run over k for each Mach, true when over Mach for each k.
local function block_index(bm, t)
  t = t + bm.first
  if not bm.korder then return t + 1 end
  local ik, im = t // bm.nmach, t % bm.nmach
  return im * bm.nk + ik + 1
end

-- `count` n x n tables of A side by side (n x n*count) or stacked (n*count x n), into blocks.
local function split_blocks(fn, A, n, count, bm, blocks, what)
  local m, c = A:size()
  local side, stack = m == n and c == n * count, m == n * count and c == n
  if not side and not stack then
    fail(fn, "%s is %dx%d, but %d tables of %dx%d need %dx%d (side by side) or %dx%d (stacked)",
      what, m, c, count, n, n, n, n * count, n * count, n)
  end
  for t = 0, count - 1 do
    blocks[block_index(bm, t)] = { A, side and 0 or t * n, side and t * n or 0 }
  end
end

local function layout(nk, nmach, first, korder)
  return { nk = nk, nmach = nmach, first = first, korder = korder }
end

-- }======================================================================

-- {====================================================================== wagner.model.modal

local modal_options = { "M", "B", "K", "g", "zeta", "bref", "k", "Q", "mach", "interpolation",
  "mach_interpolation", "extrapolate", "names", "symmetry_tol" }

-- The Q tables of Mach im (0-based) from v: one matrix (tables side by side or stacked) or a
-- list of nk matrices.
local function q_for_mach(fn, v, n, nk, nmach, im, blocks, what)
  if is_matrixlike(v) then
    split_blocks(fn, get_matrix(fn, v, what), n, nk, layout(nk, nmach, im * nk, false), blocks, what)
    return
  end
  if type(v) ~= "table" then
    fail(fn, "%s must be a list of %d matrices (one per k) or a matrix, got %s", what, nk, type(v))
  end
  local len = #v
  if len ~= nk then
    fail(fn, "%s has %d matrices, but there are %d reduced frequencies k", what, len, nk)
  end
  for ik = 1, nk do
    local w = fmt("%s[%d]", what, ik)
    local A = get_matrix(fn, v[ik], w)
    local r, c = A:size()
    if r ~= n or c ~= n then fail(fn, "%s is %dx%d, expected %dx%d (the size of M)", w, r, c, n, n) end
    blocks[im * nk + ik] = { A, 0, 0 }
  end
end

--- wagner.model.modal{M =, K =, k =, Q =, ...}: a modal model from matrices (docs/modal.lua).
function M.modal(...)
  local fn = "wagner.model.modal"
  check_nargs(fn, 1, ...)
  local opts = ...
  if type(opts) ~= "table" then fail(fn, "bad argument #1: options table expected, got %s", type(opts)) end
  check_options(fn, opts, modal_options, 1)
  local what = { M = "the generalized mass matrix", K = "the generalized stiffness matrix",
    k = "the list of reduced frequencies", Q = "the table of Q(ik)" }
  for _, key in ipairs { "M", "K", "k", "Q" } do
    if opts[key] == nil then fail(fn, "%s (%s) is required", key, what[key]) end
  end
  local spec = {}
  spec.M = get_matrix(fn, opts.M, "M")
  spec.K = get_matrix(fn, opts.K, "K")
  if opts.B ~= nil then spec.B = get_matrix(fn, opts.B, "B") end
  local n, nc = spec.M:size()
  if n ~= nc then fail(fn, "M must be square, got %dx%d", n, nc) end
  spec.k = get_numbers(fn, opts.k, "k")
  local nk = #spec.k
  parse_common(fn, opts, spec, n, false)

  local q, machgiven = opts.Q, opts.mach ~= nil
  spec.mach = machgiven and get_numbers(fn, opts.mach, "mach") or { 0 }
  local nmach = #spec.mach
  local blocks = {}
  if is_matrixlike(q) then -- one matrix: every table side by side (or stacked)
    split_blocks(fn, get_matrix(fn, q, "Q"), n, nk * nmach, layout(nk, nmach, 0, false), blocks, "Q")
  elseif type(q) ~= "table" then
    fail(fn, "Q must be a table or a matrix, got %s", type(q))
  elseif machgiven and not is_sequence(q) then
    fail(fn, "Q is keyed by Mach number, and mach is given too: give the Mach numbers one way "
      .. "(leave out mach, or make Q a list in the order of mach)")
  elseif not machgiven and not (is_sequence(q) and #q == nk and is_matrixlist(q)) then
    -- not a plain list of nk matrices: a table keyed by Mach number
    if is_sequence(q) and is_matrixlist(q) and #q ~= nk then
      fail(fn, "Q has %d matrices, but there are %d reduced frequencies k (for several Mach "
        .. "numbers key Q by Mach number, or give mach = {...})", #q, nk)
    end
    local keys = by_mach(fn, q)
    if #keys == 0 then fail(fn, "Q is empty") end
    spec.mach, nmach = keys, #keys
    for im, mach in ipairs(keys) do
      q_for_mach(fn, q[mach], n, nk, nmach, im - 1, blocks, fmt("Q[%.6g]", mach))
    end
  elseif nmach == 1 and is_matrixlist(q) and #q == nk then
    q_for_mach(fn, q, n, nk, 1, 0, blocks, "Q")
  else -- one entry per Mach number of the mach list
    if #q ~= nmach then fail(fn, "Q has %d entries, but mach lists %d Mach numbers", #q, nmach) end
    for im = 1, nmach do
      q_for_mach(fn, q[im], n, nk, nmach, im - 1, blocks, fmt("Q[%d]", im))
    end
  end
  spec.Q = blocks
  return raw.build(spec, fn)
end

-- }======================================================================

-- {====================================================================== wagner.model.from_csv

local file_options = { "M", "B", "K", "Q", "k", "mach", "g", "zeta", "bref", "interpolation",
  "mach_interpolation", "extrapolate", "names", "symmetry_tol", "order" }
local csv_options = { "dir", table.unpack(file_options) }
local op4_options = { "file", table.unpack(file_options) }

-- dir joined with name (name unchanged when absolute or without dir).
local function join(dir, name)
  if dir == nil or dir == "" or name:sub(1, 1) == "/" then return name end
  return dir .. (dir:sub(-1) == "/" and "" or "/") .. name
end

-- A core reader's error message with its own function name replaced by `what`.
local function reader_error(fn, what, err, reader)
  local msg = tostring(err)
  local p = msg:find(reader .. ": ", 1, true)
  if p then msg = msg:sub(p + #reader + 2) end
  fail(fn, "%s: %s", what, msg)
end

local function csv_path(fn, dir, v, what)
  if type(v) ~= "string" then fail(fn, "%s must be a file name, got %s", what, type(v)) end
  return join(dir, v)
end

local function read_csv(fn, path, what, complex)
  local ok, A = pcall(core.io.csv.read, path, complex and { complex = true } or nil)
  if not ok then reader_error(fn, what, A, "wagner.io.csv.read") end
  return A
end

-- Numbers from a number, list, vector or a CSV file name.
local function csv_numbers(fn, dir, v, what)
  if type(v) ~= "string" then return get_numbers(fn, v, what) end
  local A = read_csv(fn, csv_path(fn, dir, v, what), what)
  local m, n = A:size()
  if m ~= 1 and n ~= 1 then
    fail(fn, "%s: the file holds a %dx%d matrix, expected a single row or column", what, m, n)
  end
  return A:tolist()
end

-- One file with `count` n x n tables side by side: real (n*count columns) or complex as re,im
-- pairs of columns (2*n*count).
local function csv_q_file(fn, dir, v, n, count, bm, blocks, what)
  local path = csv_path(fn, dir, v, what)
  local T = read_csv(fn, path, what)
  local m, c = T:size()
  if c == 2 * n * count and m == n then
    T = read_csv(fn, path, what, true)
  elseif not (c == n * count and m == n) then
    fail(fn, "%s holds %dx%d numbers, but %d tables of %dx%d need %dx%d (real) or %dx%d "
      .. "(complex, re,im pairs of columns)", what, m, c, count, n, n, n, n * count, n, 2 * n * count)
  end
  split_blocks(fn, T, n, count, bm, blocks, what)
end

-- One Mach's tables: a file name (side by side) or a list of nk file names.
local function csv_q_mach(fn, dir, v, n, nk, nmach, im, blocks, what)
  if type(v) == "string" then
    csv_q_file(fn, dir, v, n, nk, layout(nk, nmach, im * nk, false), blocks, what)
    return
  end
  if type(v) ~= "table" or #v ~= nk then
    fail(fn, "%s must be a file name or a list of %d file names (one per k)", what, nk)
  end
  for ik = 1, nk do
    csv_q_file(fn, dir, v[ik], n, 1, layout(nk, nmach, im * nk + ik - 1, false), blocks,
      fmt("%s[%d]", what, ik))
  end
end

--- wagner.model.from_csv{dir =, M =, K =, Q =, k =, bref =, ...} (docs/modal.lua).
function M.from_csv(...)
  local fn = "wagner.model.from_csv"
  check_nargs(fn, 1, ...)
  local opts = ...
  if type(opts) ~= "table" then fail(fn, "bad argument #1: options table expected, got %s", type(opts)) end
  check_options(fn, opts, csv_options, 1)
  local dir = opts.dir
  if dir ~= nil then
    if type(dir) ~= "string" and type(dir) ~= "number" then
      fail(fn, "dir must be a folder name, got %s", type(dir))
    end
    dir = tostring(dir)
  end
  for _, key in ipairs { "M", "K", "k", "Q" } do
    if opts[key] == nil then fail(fn, "%s is required", key) end
  end
  local spec = {}
  spec.M = read_csv(fn, csv_path(fn, dir, opts.M, "M"), "M")
  spec.K = read_csv(fn, csv_path(fn, dir, opts.K, "K"), "K")
  if opts.B ~= nil then spec.B = read_csv(fn, csv_path(fn, dir, opts.B, "B"), "B") end
  local n, nc = spec.M:size()
  if n ~= nc then fail(fn, "M must be square, got %dx%d", n, nc) end
  spec.k = csv_numbers(fn, dir, opts.k, "k")
  if opts.zeta ~= nil then
    spec.zeta = csv_numbers(fn, dir, opts.zeta, "zeta")
    if #spec.zeta ~= n then
      fail(fn, "zeta has %d damping ratios, but the model has %d modes", #spec.zeta, n)
    end
  end
  parse_common(fn, opts, spec, n, true)
  local korder = choice(fn, opts, "order", { "mach", "k" }) == "k"
  local machgiven = opts.mach ~= nil
  spec.mach = machgiven and csv_numbers(fn, dir, opts.mach, "mach") or { 0 }
  local nk, nmach = #spec.k, #spec.mach
  local q, blocks = opts.Q, {}
  if type(q) == "string" then -- one file with every table
    csv_q_file(fn, dir, q, n, nk * nmach, layout(nk, nmach, 0, korder), blocks, "Q")
  elseif type(q) ~= "table" then
    fail(fn, "Q must be a file name or a table of file names, got %s", type(q))
  elseif not machgiven and not is_sequence(q) then -- keyed by Mach number
    local keys = by_mach(fn, q)
    spec.mach, nmach = keys, #keys
    for im, mach in ipairs(keys) do
      csv_q_mach(fn, dir, q[mach], n, nk, nmach, im - 1, blocks, fmt("Q[%.6g]", mach))
    end
  elseif nmach == 1 and #q == nk then -- one file per k
    csv_q_mach(fn, dir, q, n, nk, 1, 0, blocks, "Q")
  elseif #q == nmach then -- one entry per Mach
    for im = 1, nmach do
      csv_q_mach(fn, dir, q[im], n, nk, nmach, im - 1, blocks, fmt("Q[%d]", im))
    end
  else
    fail(fn, "Q lists %d files, but there are %d reduced frequencies and %d Mach numbers", #q, nk, nmach)
  end
  spec.Q = blocks
  return raw.build(spec, fn)
end

-- }======================================================================

-- {====================================================================== OUTPUT4

--- wagner.io.op4.write(path, matrices [, opts]) (docs/modal.lua): a list of {"NAME", matrix}
-- pairs keeps its order; a map {NAME = matrix} is written sorted by name.
function M.op4_write(...)
  local fn = "wagner.io.op4.write"
  check_nargs(fn, 3, ...)
  local path, mats, opts = ...
  if type(path) ~= "string" then fail(fn, "bad argument #1: file name expected, got %s", type(path)) end
  if type(mats) ~= "table" then
    fail(fn, 'bad argument #2: table of matrices expected ({NAME = matrix} or {{"NAME", matrix}, '
      .. "...}), got %s", type(mats))
  end
  check_options(fn, opts, { "storage", "precision", "exponent" }, 3)
  opts = opts or {}
  local storage = ({ dense = 0, strings = 1, bigmat = 2 })[choice(fn, opts, "storage",
    { "dense", "strings", "bigmat" })]
  local single = choice(fn, opts, "precision", { "double", "single" }) == "single"
  local exponent = choice(fn, opts, "exponent", { "E", "D" })
  local names, list = {}, {}
  if next(mats) == nil then fail(fn, "bad argument #2: no matrix to write") end
  if is_sequence(mats) then
    for i = 1, #mats do
      local pair = mats[i]
      local name = type(pair) == "table" and pair[1] or nil
      if type(name) ~= "string" then
        fail(fn, 'bad argument #2: entry %d must be a pair {"NAME", matrix}', i)
      end
      names[i] = name
      list[i] = get_matrix(fn, pair[2], fmt("matrix %.16s", name))
    end
  else
    for name in pairs(mats) do
      if type(name) ~= "string" then
        fail(fn, "bad argument #2: keys must be matrix names, got a %s key", type(name))
      end
      names[#names + 1] = name
    end
    table.sort(names) -- a reproducible file
    for i, name in ipairs(names) do list[i] = get_matrix(fn, mats[name], fmt("matrix %.16s", name)) end
  end
  raw.op4_write(path, names, list, storage, single, exponent)
end

-- The matrix `name` of an OUTPUT4 map (nil if optional and absent).
local function op4_lookup(fn, map, order, name, what, path, optional)
  local A = map[name]
  if A ~= nil then return A end
  if optional then return nil end
  local held = {}
  for i, e in ipairs(order) do held[i] = e.name end
  fail(fn, "%s: no matrix named %s in '%s' (it holds %s)", what, name, path, table.concat(held, ", "))
end

--- wagner.model.from_op4{file =, k =, bref =, ...} (docs/modal.lua).
function M.from_op4(...)
  local fn = "wagner.model.from_op4"
  check_nargs(fn, 1, ...)
  local opts = ...
  if type(opts) ~= "table" then fail(fn, "bad argument #1: options table expected, got %s", type(opts)) end
  check_options(fn, opts, op4_options, 1)
  local path = opts.file
  if type(path) ~= "string" then
    fail(fn, "file (the OUTPUT4 file name) is required, got %s", type(path))
  end
  if opts.k == nil then
    fail(fn, "k (the reduced frequencies of the tables) is required: OUTPUT4 files do not carry it")
  end
  -- the names of the matrices, checked before the file is read (Nastran's by default)
  local nm, keys, bgiven = { "MHH", "BHH", "KHH" }, { "M", "B", "K" }, false
  for i, key in ipairs(keys) do
    local v = opts[key]
    if type(v) == "string" then
      nm[i] = v
      if key == "B" then bgiven = true end
    elseif key == "B" and v == false then
      nm[i] = nil -- B = false: no damping matrix
    elseif v ~= nil then
      fail(fn, "%s must be the name of a matrix in the file, got %s", key, type(v))
    end
  end
  local q = opts.Q
  if q == nil then q = "QHH" end
  if type(q) ~= "string" and type(q) ~= "table" then
    fail(fn, "Q must be a matrix name or a list of names, got %s", type(q))
  end
  local korder = choice(fn, opts, "order", { "mach", "k" }) == "k"
  local ok, map, order = pcall(core.io.op4.read, path)
  if not ok then
    local msg = tostring(map)
    fail(fn, "%s", (msg:gsub("^wagner%.io%.op4%.read: ", "")))
  end
  local spec = {}
  spec.M = op4_lookup(fn, map, order, nm[1], "M", path, false)
  spec.K = op4_lookup(fn, map, order, nm[3], "K", path, false)
  if nm[2] ~= nil then spec.B = op4_lookup(fn, map, order, nm[2], "B", path, not bgiven) end
  local n, nc = spec.M:size()
  if n ~= nc then fail(fn, "M (%s) must be square, got %dx%d", nm[1], n, nc) end
  spec.k = get_numbers(fn, opts.k, "k")
  spec.mach = opts.mach ~= nil and get_numbers(fn, opts.mach, "mach") or { 0 }
  parse_common(fn, opts, spec, n, true)
  local nk, nmach = #spec.k, #spec.mach
  local total, blocks = nk * nmach, {}
  if type(q) == "string" then
    local A = op4_lookup(fn, map, order, q, "Q", path, false)
    split_blocks(fn, A, n, total, layout(nk, nmach, 0, korder), blocks, fmt("Q (%.16s)", q))
  else
    local len = #q
    if len ~= nmach and len ~= total then
      fail(fn, "Q lists %d matrices: give one per Mach number (%d, each with the %d k side by "
        .. "side) or one per (Mach, k) pair (%d)", len, nmach, nk, total)
    end
    for i = 1, len do
      local qn = q[i]
      if type(qn) ~= "string" then fail(fn, "Q[%d] must be a matrix name, got %s", i, type(qn)) end
      local A = op4_lookup(fn, map, order, qn, "Q", path, false)
      local w = fmt("Q[%d] (%.16s)", i, qn)
      local r, c = A:size()
      if len == nmach and (len ~= total or c == n * nk or r == n * nk) then
        split_blocks(fn, A, n, nk, layout(nk, nmach, (i - 1) * nk, false), blocks, w)
      else
        local one = {}
        split_blocks(fn, A, n, 1, layout(1, 1, 0, false), one, w)
        blocks[block_index(layout(nk, nmach, i - 1, korder), 0)] = one[1]
      end
    end
  end
  spec.Q = blocks
  return raw.build(spec, fn)
end

-- }======================================================================

-- Installed into the core tables, so wagner.model and wagner.io (the same tables) carry them.
core.model.modal = M.modal
core.model.from_csv = M.from_csv
core.model.from_op4 = M.from_op4
core.io.op4.write = M.op4_write

return M
