--- Seed corpora of the fuzz harnesses (tests/fuzz/corpus/<harness>/), from the repository's own
-- data (tests/data, models/) and from small files written by the engine's own writers, as the
-- specs write them. Run from the repository root:
--   ./build/wagner tests/fuzz/make_corpus.lua [out-folder]      (default tests/fuzz/corpus)
-- The files are committed; run this again when a file format changes.
local wg = require "wagner"

local out = arg and arg[1] or "tests/fuzz/corpus"

local function sh(cmd)
  local ok = os.execute(cmd)
  if not ok then error("make_corpus: failed: " .. cmd) end
end
local function dir(name)
  sh("mkdir -p '" .. out .. "/" .. name .. "'")
  return out .. "/" .. name .. "/"
end
local function copy(src, dst)
  local f = assert(io.open(src, "rb"))
  local text = f:read("a")
  f:close()
  local g = assert(io.open(dst, "wb"))
  assert(g:write(text))
  assert(g:close())
end
local function write(dst, text)
  local g = assert(io.open(dst, "wb"))
  assert(g:write(text))
  assert(g:close())
end
local function copy_files(list, names)
  for _, n in ipairs(names) do
    for _, d in ipairs(list) do copy(n, d .. (n:match("[^/]+$"))) end
  end
end

-- OUTPUT4: the reader's fixtures and the Goland wing's matrices (C reader and the binding)
local op4, op4_lua = dir("op4"), dir("op4_lua")
local op4_files = {}
for _, n in ipairs { "bigmat", "dense_cd", "dense_cs", "dense_rd", "dense_rs", "multi", "sparse_strings",
                     "written_bigmat", "written_single_d", "written_strings" } do
  op4_files[#op4_files + 1] = "tests/data/op4/" .. n .. ".op4"
end
op4_files[#op4_files + 1] = "models/goland/goland.op4"
copy_files({ op4, op4_lua }, op4_files)
-- a small modal model (MHH, KHH, QHH of two tables) for wagner.model.from_op4
do
  local M, K = wg.mat.new { { 2, 0 }, { 0, 1 } }, wg.mat.new { { 3, -1 }, { -1, 2 } }
  local Q0 = wg.mat.new { { 0.1, 0.2 }, { -0.3, 0.4 } }
  local Q1 = wg.mat.new { { wg.complex(0.1, 0.05), 0.2 }, { -0.3, wg.complex(0.4, -0.1) } }
  local p = os.tmpname()
  wg.io.op4.write(p, { { "MHH", M }, { "KHH", K }, { "QHH", wg.mat.hcat(Q0, Q1) } })
  copy(p, op4_lua .. "modal2.op4")
  copy(p, op4 .. "modal2.op4")
  os.remove(p)
end

-- CSV matrices: the Goland wing's, the Leishman-Beddoes tables, a complex one as re,im pairs
local csv, csv_lua = dir("csv"), dir("csv_lua")
copy_files({ csv, csv_lua }, { "models/goland/M.csv", "models/goland/K.csv", "models/goland/B.csv",
  "models/goland/k.csv", "tests/data/lb/leishman_crouse1989.csv", "tests/data/lb/naca0012_table1.csv",
  "tests/data/lb/mcalister_frames.csv" })
do
  local p = os.tmpname()
  wg.io.csv.write(p, wg.mat.new { { wg.complex(1 / 3, -2), 0 }, { wg.complex(0, 1e-300), wg.complex(-5, 7) } })
  copy(p, csv .. "complex.csv")
  copy(p, csv_lua .. "complex.csv")
  os.remove(p)
  write(csv .. "header_comments.csv", "# a comment\nx;y;z\n1 ; 2.5D-3 ; -4e+2\n% another\n\n7\t8\t9\n")
  write(csv_lua .. "header_comments.csv", "# a comment\nx;y;z\n1 ; 2.5D-3 ; -4e+2\n% another\n\n7\t8\t9\n")
end

-- branches: LCO and equilibrium branches of the Hopf normal form (as tests/lua/cont_spec.lua),
-- saved as JSON (Branch:save) and CSV (Branch:csv)
local bj, bc = dir("branch_json"), dir("branch_csv")
do
  local s = wg.system {
    nx = 2, params = { mu = -0.5, w = 2 }, names = { "x", "y" },
    f = function(_, x, p)
      local r2 = x[1] ^ 2 + x[2] ^ 2
      return { p.mu * x[1] - p.w * x[2] - x[1] * r2, p.w * x[1] + p.mu * x[2] - x[2] * r2 }
    end,
  }
  local eq = wg.cont.equilibria(s, { param = "mu", x0 = { 0, 0 }, pmax = 0.5, progress = false })
  local h = wg.cont.hopf(s, { param = "mu", near = -0.1 })
  local lco = wg.cont.lco(s, h, { pmax = 0.3, progress = false })
  for name, b in pairs { equilibria = eq, lco = lco } do
    b:save(bj .. name .. ".json")
    b:csv(bc .. name .. ".csv")
  end
end

-- RBF networks (RBF:save), with and without metadata
local rb = dir("rbf")
do
  local X, Y = wg.mat.zeros(12, 2), wg.mat.zeros(12, 1)
  for i = 1, 12 do
    local a, b = math.sin(i), math.cos(2 * i)
    X:set(i, 1, a); X:set(i, 2, b); Y:set(i, 1, math.exp(-(a * a + b * b)))
  end
  wg.rbf.train(X, Y):save(rb .. "all.rbf.json")
  wg.rbf.train(X, Y, { bias = true, method = "ols", centres = 5 }):save(rb .. "ols_meta.rbf.json",
    { source = "corpus", speeds = { 1.5, 2.25 }, dt = 0.1 })
end

-- NARX ROMs (NARX:save) and training records from CSV (as tests/lua/rom_spec.lua)
local rj, rc = dir("rom_json"), dir("rom_csv")
do
  local n = 60
  local U, Y = wg.mat.zeros(n, 1), wg.mat.zeros(n, 1)
  for k = 1, n do U:set(k, 1, math.sin(0.7 * k) + 0.3 * math.cos(1.9 * k)) end
  for k = 3, n do
    Y:set(k, 1, 0.5 * Y(k - 1, 1) - 0.2 * Y(k - 2, 1) + math.tanh(U(k, 1)) - 0.3 * U(k - 1, 1) ^ 2)
  end
  local rec = { u = U, y = Y, ds = 1 }
  wg.rom.train { records = { rec }, m = 1, n = 2, sigma = 2, linear = false, progress = false }
    :save(rj .. "narx.json", { note = "corpus" })
  wg.rom.train { records = { rec }, m = 1, n = 1, sigma = 2, progress = false }:save(rj .. "narx_linear.json")
  local lines = { "time,alpha,h,cl,cm" }
  for k = 1, 20 do
    lines[#lines + 1] = string.format("%d,%.17g,%.17g,%.17g,%.17g", k, 0.01 * k, -0.02 * k, 0.1 * k, -0.01 * k)
  end
  write(rc .. "named.csv", table.concat(lines, "\n") .. "\n")
  lines = {}
  for k = 1, 12 do lines[#lines + 1] = string.format("%.6g,%.6g", U(k, 1), Y(k, 1)) end
  write(rc .. "numbered.csv", table.concat(lines, "\n") .. "\n")
end

-- model data files: the bundled models
local dd = dir("data")
copy_files({ dd }, { "models/bact.lua", "models/hodges_pierce_section.lua", "models/lee_airfoil.lua",
  "models/nata.lua", "models/stall_flutter_section.lua", "models/goland/goland.lua" })

print("make_corpus: wrote " .. out)
