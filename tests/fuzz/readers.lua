--- The readers the Lua-level fuzz harnesses call (fuzz_lua.c): readers[name] = {ext =, read =}.
-- read(path) is called under pcall with the fuzzed file at path: an error is a refusal (fine),
-- a crash, a leak, a sanitizer report or a hang is a finding. After a successful read the result
-- is used the way a user would (its info, its points, a re-encoding, an evaluation), so a reader
-- that accepts an inconsistent file is caught by the code that trusts it.
local wg = require "wagner"

local readers = {}

-- try(f, ...): pcall, reporting an error to the harness (counted, and kept when it names no
-- function)
local note = rawget(_G, "wg_fuzz_note") or function() end
local function try(f, ...)
  local r = table.pack(pcall(f, ...))
  if not r[1] then note(r[2]) end
  return table.unpack(r, 1, r.n)
end

-- OUTPUT4 through the binding's copy (wagner.io.op4.read) and, when the file has the matrices
-- of a modal model, through wagner.model.from_op4
readers.op4_lua = { ext = ".op4", read = function(path)
  local map, list = wg.io.op4.read(path)
  for _, h in ipairs(list) do
    local A = map[h.name]
    if A then local _ = A:nrows() * A:ncols(); try(A.norm, A) end
  end
  local M, K, Q = map.MHH, map.KHH, map.QHH
  if M and K and Q and M:nrows() > 0 and Q:nrows() == M:nrows() and Q:ncols() % Q:nrows() == 0 then
    local nk = Q:ncols() // Q:nrows()
    if nk >= 1 and nk <= 64 then
      local ks = {}
      for i = 1, nk do ks[i] = 0.1 * (i - 1) end
      local ok, m = try(wg.model.from_op4, { file = path, k = ks, bref = 1 })
      if ok then try(m.Q, m, 0.05, 0) end
    end
  end
end }

-- CSV matrices through the binding (wagner.io.csv.read, real and complex) and the same file as
-- every matrix of wagner.model.from_csv
readers.csv_lua = { ext = ".csv", read = function(path)
  local A = wg.io.csv.read(path)
  local _ = A:nrows() * A:ncols()
  try(wg.io.csv.read, path, { complex = true })
  local ok, m = try(wg.model.from_csv, { M = path, K = path, Q = path, k = path, bref = 1 })
  if ok then try(m.Q, m, 0, 0) end
end }

-- branch files (Branch:save JSON and Branch:csv CSV) through wagner.cont.load
local function branch(path)
  local b = wg.cont.load(path)
  local info = b:info()
  local _ = #b, info.nx
  b:points()
  b:special()
  try(b.csv, b)
  try(b.summary, b)
  try(wg.json.encode, b:json())
end
readers.branch_json = { ext = ".json", read = branch }
readers.branch_csv = { ext = ".csv", read = branch }

-- RBF networks (RBF:save) through wagner.rbf.load, then evaluated at the origin
readers.rbf = { ext = ".json", read = function(path)
  local net = wg.rbf.load(path)
  local info = net:info()
  try(net.eval, net, wg.mat.zeros(info.s, 1))
  try(net.to_table, net)
  net:close()
end }

-- NARX ROM files (NARX:save) through wagner.rom.load, then a short prediction
readers.rom_json = { ext = ".json", read = function(path)
  local net = wg.rom.load(path)
  local info = net:info()
  if info.inputs >= 1 and info.inputs <= 64 and info.outputs >= 1 and info.outputs <= 64 then
    try(net.predict, net, wg.mat.zeros(8, info.inputs), wg.mat.zeros(8, info.outputs))
  end
  try(net.to_table, net)
  net:close()
end }

-- ROM training records from CSV (wagner.rom.read_csv), by column number and by header name
readers.rom_csv = { ext = ".csv", read = function(path)
  try(wg.rom.read_csv, path, { u = { "h", "alpha" }, y = { "cl", "cm" }, ds = 0.5 })
  local r = wg.rom.read_csv(path, { u = { 1 }, y = { 2 }, ds = 1 })
  local _ = r.u:nrows() + r.y:nrows()
end }

-- model data files through the sandboxed loader (wagner.data.load). The file runs in a
-- coroutine with a hook of its own (no Lua coverage), so the table it returns is walked here:
-- tables of other shapes reach these lines other numbers of times, which libFuzzer counts as
-- new features, and keeps seeds and mutants of other shapes apart.
local function walk(v, depth)
  if type(v) ~= "table" or depth > 32 then return 0 end
  local n = 0 -- each kind of key and value on a line of its own
  for k, x in pairs(v) do
    if math.type(k) == "integer" then n = n + 1
    elseif math.type(k) == "float" then n = n + 1
    elseif type(k) == "string" then n = n + #k
    end
    local tx = math.type(x) or type(x)
    if tx == "table" then n = n + walk(x, depth + 1)
    elseif tx == "integer" then n = n + 1
    elseif tx == "float" then n = n + 1
    elseif tx == "string" then n = n + #x
    elseif tx == "boolean" then n = n + 1
    end
  end
  return n
end
readers.data = { ext = ".lua", read = function(path)
  walk(wg.data.load(path), 1)
end }

return readers
