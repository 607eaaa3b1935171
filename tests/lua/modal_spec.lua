-- Modal models with tabulated Q(ik) from Lua: wagner.model.modal and its table forms,
-- wagner.model.from_csv / from_op4, wagner.io.op4 and wagner.io.csv. Expected values come from
-- the tables themselves (a tabulated point is returned exactly), from functions the spline
-- reproduces exactly (cubics), or from the fixtures' stated contents (tests/data/op4/README.md).
local wg = require "wagner"
local M = wg.mat
local C = wg.complex

local src = os.getenv("WG_SOURCE_DIR") or "."
local fixtures = src .. "/tests/data/op4"

local function tmpdir()
  local base = os.tmpname()
  os.remove(base)
  assert(os.execute("mkdir -p '" .. base .. "'"))
  return base
end

local function rmdir(d) os.execute("rm -rf '" .. d .. "'") end

-- a cubic per element (complex coefficients), sampled into n x n tables
local function cubic(i, j, k)
  return C(1 + i - 0.5 * j + 0.2 * k ^ 3, (i - j) * k - 0.3 * k * k)
end
local function table_at(n, k)
  local Q = M.zeros(n, n, "complex")
  for i = 1, n do for j = 1, n do Q:set(i, j, cubic(i, j, k)) end end
  return Q
end

local ks = { 0, 0.1, 0.25, 0.5, 0.8, 1.2, 2.0 }
local Mm = M.new { { 2, 0.1 }, { 0.1, 1 } }
local Kk = M.new { { 50, 0 }, { 0, 200 } }
local function qlist(n, shift)
  local t = {}
  for i, k in ipairs(ks) do t[i] = table_at(n, k) + (shift or 0) end
  return t
end

local function same(A, B) return A:maxdiff(B) == 0 end

describe("wagner.model.modal", function()
  it("builds a model whose Q is exact at the table and a spline in between", function()
    local m = wg.model.modal { M = Mm, K = Kk, k = ks, Q = qlist(2), bref = 0.75 }
    local info = m:info()
    assert.equal("modal", info.kind)
    assert.equal(2, info.n)
    assert.equal(0.75, info.bref)
    for i, k in ipairs(ks) do assert.is_true(same(m:Q(k), table_at(2, k))) end
    -- not-a-knot splines reproduce cubics
    for _, k in ipairs { 0.05, 0.33, 0.9, 1.7 } do
      assert.is_true(m:Q(k):maxdiff(table_at(2, k)) < 1e-12)
    end
    local Ms, Bs, Ks = m:matrices()
    assert.is_true(same(Ms, Mm) and same(Ks, Kk) and same(Bs, M.zeros(2, 2)))
  end)

  it("accepts tables of rows, a stacked matrix, a Mach-keyed table and a mach list", function()
    local rows = {}
    for i, Q in ipairs(qlist(2)) do rows[i] = Q:totable() end
    local m1 = wg.model.modal { M = Mm:totable(), K = Kk:totable(), k = M.new(ks), Q = rows }
    local side = M.hcat(table.unpack(qlist(2)))
    local stack = M.vcat(table.unpack(qlist(2)))
    local m2 = wg.model.modal { M = Mm, K = Kk, k = ks, Q = side }
    local m3 = wg.model.modal { M = Mm, K = Kk, k = ks, Q = stack }
    local m4 = wg.model.modal { M = Mm, K = Kk, k = ks, Q = { [0.3] = qlist(2), [0.7] = side + 1 } }
    local m5 = wg.model.modal { M = Mm, K = Kk, k = ks, mach = { 0.3, 0.7 }, Q = { qlist(2), qlist(2, 1) } }
    local m6 = wg.model.modal { M = Mm, K = Kk, k = ks, mach = 0.5, Q = qlist(2) }
    for _, k in ipairs { 0, 0.4, 2.0 } do
      local ref = m1:Q(k)
      assert.is_true(same(m2:Q(k), ref) and same(m3:Q(k), ref) and same(m6:Q(k, 0.5), ref))
      assert.is_true(same(m4:Q(k, 0.3), ref) and same(m5:Q(k, 0.3), ref))
      -- halfway in Mach: the table plus one half
      assert.is_true(m4:Q(k, 0.5):maxdiff(ref + 0.5) < 1e-14)
      assert.is_true(same(m5:Q(k, 0.7), m4:Q(k, 0.7)))
    end
    local t = wg.model.modal_table(m4)
    assert.same({ 0.3, 0.7 }, t.mach)
    assert.equal(#ks, #t.Q[2])
    assert.is_true(same(t.Q[2][3], table_at(2, ks[3]) + 1))
    assert.equal("spline", t.interpolation)
  end)

  it("converts damping ratios, keeps g and names, and offers linear and nearest", function()
    local m = wg.model.modal { M = M.diag { 2, 1 }, K = Kk, k = ks, Q = qlist(2), zeta = { 0.01, 0.02 },
                               g = 0.03, names = { "bending", "torsion" },
                               interpolation = "linear", mach_interpolation = "nearest" }
    local _, B = m:matrices()
    assert.is_true(math.abs(B(1, 1) - 2 * 0.01 * math.sqrt(50 * 2)) < 1e-15)
    assert.is_true(math.abs(B(2, 2) - 2 * 0.02 * math.sqrt(200)) < 1e-15)
    assert.equal(0.03, m:info().g)
    local t = wg.model.modal_table(m)
    assert.same({ "bending", "torsion" }, t.names)
    assert.equal("linear", t.interpolation)
    assert.equal("nearest", t.mach_interpolation)
    -- linear: the chord between the neighbours
    local s = (0.6 - 0.5) / (0.8 - 0.5)
    assert.is_true(m:Q(0.6):maxdiff(table_at(2, 0.5) * (1 - s) + table_at(2, 0.8) * s) < 1e-14)
  end)

  it("refuses k and Mach outside the table, unless extrapolation is asked for in k", function()
    local m = wg.model.modal { M = Mm, K = Kk, k = { 0.1, 0.5, 1, 2 }, Q = { Mm, Mm, Mm, Mm } }
    local ok, err = pcall(m.Q, m, 0.05)
    assert.is_false(ok)
    assert.truthy(err:find("k = 0.05 is below the first tabulated k = 0.1", 1, true))
    ok, err = pcall(m.Q, m, 2.5)
    assert.truthy(err:find("k = 2.5 is above the last tabulated k = 2", 1, true))
    ok, err = pcall(m.Q, m, 1, 0.2)
    assert.truthy(err:find("Model:Q: Q is tabulated only at Mach 0, got Mach 0.2", 1, true))
    local e = wg.model.modal { M = Mm, K = Kk, k = { 0.1, 0.5, 1, 2 }, Q = { Mm, Mm, Mm, Mm }, extrapolate = true }
    assert.is_true(e:Q(3):maxdiff(Mm:to_complex()) < 1e-14)
    assert.is_true(e:Q(0):maxdiff(Mm:to_complex()) < 1e-14)
  end)

  it("names the function, the matrix, the entry and the numbers in its errors", function()
    local function err_of(opts)
      local ok, e = pcall(wg.model.modal, opts)
      assert.is_false(ok)
      return e
    end
    local base = function() return { M = Mm, K = Kk, k = ks, Q = qlist(2) } end
    local o = base(); o.M = nil
    assert.truthy(err_of(o):find("wagner.model.modal: M (the generalized mass matrix) is required", 1, true))
    o = base(); o.typo = 1
    assert.truthy(err_of(o):find("unknown option 'typo'", 1, true))
    o = base(); o.K = M.new { { 50, 1 }, { 0, 200 } }
    assert.truthy(err_of(o):find("K is not symmetric: K(2,1) = 0 but K(1,2) = 1", 1, true))
    o = base(); o.M = M.new { { 1, 2 }, { 2, 1 } }
    assert.truthy(err_of(o):find("M (the generalized mass) is not positive definite", 1, true))
    o = base(); o.k = { 0, 0.1, 0.25, 0.5, 0.8, 0.8, 2.0 }
    assert.truthy(err_of(o):find("k must be strictly increasing, but k[6] = 0.8 follows k[5] = 0.8", 1, true))
    o = base(); o.Q[3] = M.eye(3)
    assert.truthy(err_of(o):find("Q[3] is 3x3, expected 2x2", 1, true))
    o = base(); table.remove(o.Q)
    assert.truthy(err_of(o):find("Q has 6 matrices, but there are 7 reduced frequencies k", 1, true))
    o = base(); o.Q[2] = o.Q[2]:copy(); o.Q[2]:set(1, 2, C(0 / 0, 0))
    assert.truthy(err_of(o):find("Q at Mach 0, k = 0.1 (Mach 1 of 1, k 2 of 7): element (1,2) is NaN", 1, true))
    o = base(); o.interpolation = "cubic"
    assert.truthy(err_of(o):find('interpolation must be one of "spline", "linear", got "cubic"', 1, true))
    o = base(); o.names = { "a" }
    assert.truthy(err_of(o):find("names has 1 entries, but the model has 2 modes", 1, true))
    o = base(); o.zeta = { 0.1, 0.1 }
    assert.truthy(err_of(o):find("need a diagonal M, but M(2,1) = 0.1", 1, true))
    o = base(); o.B = Kk; o.zeta = { 0, 0 }
    assert.truthy(err_of(o):find("either B or zeta", 1, true))
    o = base(); o.M = { { 1, 2 }, { 3 } }
    assert.truthy(err_of(o):find("wagner.model.modal: M: row 2 has 1 elements but row 1 has 2", 1, true))
    o = base(); o.Q = { [0] = qlist(2), [0.5] = qlist(2) }; o.mach = { 0, 0.5 }
    assert.truthy(err_of(o):find("Q is keyed by Mach number, and mach is given too", 1, true))
    o = base(); o.Q = { [0] = qlist(2), [0.5] = { Mm } }
    assert.truthy(err_of(o):find("Q[0.5] has 1 matrices, but there are 7 reduced frequencies k", 1, true))
    local ok, e = pcall(wg.model.modal_table, wg.model.section and M.eye(2) or M.eye(2))
    assert.is_false(ok)
    assert.truthy(e:find("wagner.model.modal_table: bad argument #1: wagner.Model expected", 1, true))
  end)
end)

describe("wagner.io.op4", function()
  it("reads every variant of the fixtures", function()
    local t, list = wg.io.op4.read(fixtures .. "/dense_rd.op4")
    assert.equal("KAA", list[1].name)
    assert.equal(2, list[1].type)
    assert.is_true(same(t.KAA, M.new { { 1, 0, 0 }, { -0.25, 0, -4e-3 }, { 300, 0, 1.2345678901234567e10 } }))
    t = wg.io.op4.read(fixtures .. "/dense_cd.op4")
    assert.is_true(same(t.ZCD, M.new { { C(1, 2), 0 }, { C(-3, 0.4), C(5, -6) } }))
    t, list = wg.io.op4.read(fixtures .. "/bigmat.op4")
    assert.is_true(list[1].bigmat)
    assert.is_true(same(t.BIGZ, M.new { { 0, 2 }, { C(1, -1), 0 }, { 0, 0 }, { 0, C(0, 3) } }))
    t = wg.io.op4.read(fixtures .. "/sparse_strings.op4")
    assert.is_true(same(t.SPS, M.new { { 1, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 }, { 4, 0, 0 }, { 5, 0, 7 } }))
    t = wg.io.op4.read(fixtures .. "/dense_rs.op4")
    assert.equal(3.5e-101, t.ARS(5, 2))
    t, list = wg.io.op4.read(fixtures .. "/multi.op4")
    assert.same({ "MHH", "NULL", "KHH", "LENIENT" }, { list[1].name, list[2].name, list[3].name, list[4].name })
    assert.is_true(same(t.NULL, M.zeros(3, 3)))
    assert.equal(11, list[3].line)
  end)

  it("writes what it reads, in every storage, and names repeated matrices", function()
    local A = M.random(6, 4, { seed = 7 })
    A:set(2, 2, 0); A:set(3, 2, 0); A:set(1, 4, 0)
    local Z = M.random(3, 3, { seed = 8, kind = "complex" })
    local d = tmpdir()
    for _, st in ipairs { "dense", "strings", "bigmat" } do
      local f = d .. "/x.op4"
      wg.io.op4.write(f, { ZMAT = Z, AMAT = A }, { storage = st, exponent = "D" })
      local t, list = wg.io.op4.read(f)
      assert.same({ "AMAT", "ZMAT" }, { list[1].name, list[2].name }) -- a map is written sorted
      assert.is_true(same(t.AMAT, A) and same(t.ZMAT, Z))
      assert.equal(st == "bigmat", list[1].bigmat)
    end
    wg.io.op4.write(d .. "/s.op4", { { "ZZ", A }, { "AA", Z } }, { precision = "single" })
    local t, list = wg.io.op4.read(d .. "/s.op4")
    assert.same({ "ZZ", "AA" }, { list[1].name, list[2].name }) -- a list keeps its order
    assert.equal(1, list[1].type)
    assert.is_true(t.ZZ:maxdiff(A) < 1e-9)
    wg.io.op4.write(d .. "/dup.op4", { { "Q", A }, { "Q", Z } })
    t = wg.io.op4.read(d .. "/dup.op4")
    assert.is_true(same(t.Q, A) and same(t["Q#2"], Z))
    local ok, err = pcall(wg.io.op4.write, d .. "/bad.op4", { TOOLONGNAME = A })
    assert.truthy(err:find("wagner.io.op4.write: matrix name 'TOOLONGNAME' must have 1 to 8 characters", 1, true))
    ok, err = pcall(wg.io.op4.write, d .. "/bad.op4", { A = A }, { storage = "packed" })
    assert.truthy(err:find('storage must be one of "dense", "strings", "bigmat"', 1, true))
    ok, err = pcall(wg.io.op4.read, d .. "/nothing.op4")
    assert.truthy(err:find("wagner.io.op4.read: cannot open", 1, true))
    rmdir(d)
  end)

  it("refuses a header that claims more elements than the limit, which can be raised", function()
    -- 100 bytes that declare an 11585 x 11585 complex matrix (2.1 GB): refused before anything
    -- is allocated; a limit raised past it reads the (almost empty) matrix
    local p = os.tmpname()
    local f = assert(io.open(p, "w"))
    f:write("   11585   11585       1       4ZCD     1P,3D23.16\n   11586       1       1\n 1.0000000000000000D+00\n")
    f:close()
    assert.equal(2 ^ 24, wg.io.op4.max_elements)
    local ok, msg = pcall(wg.io.op4.read, p)
    assert.is_false(ok)
    assert.truthy(msg:find("matrix ZCD is 11585x11585, larger than the reader's limit of 16777216 elements "
                           .. "(wagner.io.op4.max_elements)", 1, true), msg)
    -- a small matrix passes under a small limit, a larger one is refused by it
    local q = os.tmpname()
    wg.io.op4.write(q, { { "A", wg.mat.eye(3) } })
    wg.io.op4.max_elements = 9
    local ok2 = pcall(wg.io.op4.read, q)
    wg.io.op4.max_elements = 8
    local ok3, msg3 = pcall(wg.io.op4.read, q)
    wg.io.op4.max_elements = 0
    local ok4, msg4 = pcall(wg.io.op4.read, q)
    wg.io.op4.max_elements = 2 ^ 24
    os.remove(p)
    os.remove(q)
    assert.is_true(ok2)
    assert.is_false(ok3)
    assert.truthy(msg3:find("is 3x3, larger than the reader's limit of 8 elements", 1, true), msg3)
    assert.is_false(ok4)
    assert.truthy(msg4:find("wagner.io.op4.max_elements must be an integer >= 1, got 0", 1, true), msg4)
  end)

  it("reports the file and the line of a malformed file", function()
    local d = tmpdir()
    local f = io.open(d .. "/t.op4", "w")
    f:write("       2       2       1       2KHH     1P,3E23.16\n       1       1       4\n 1.0000000000000000E+00\n")
    f:close()
    local ok, err = pcall(wg.io.op4.read, d .. "/t.op4")
    assert.is_false(ok)
    assert.truthy(err:find("t.op4:2: column 1 of KHH announces 4 words (2 double-precision numbers) but 1 numbers follow", 1, true))
    rmdir(d)
  end)
end)

describe("wagner.io.csv and wagner.model.from_csv", function()
  it("reads and writes matrices, complex ones as re,im pairs", function()
    local d = tmpdir()
    local Z = M.new { { C(1 / 3, -2), 0 }, { C(0, 1e-300), C(-5, 7) } }
    wg.io.csv.write(d .. "/z.csv", Z)
    assert.is_true(same(wg.io.csv.read(d .. "/z.csv", { complex = true }), Z))
    assert.equal(4, wg.io.csv.read(d .. "/z.csv"):ncols())
    local ok, err = pcall(wg.io.csv.read, d .. "/none.csv")
    assert.truthy(err:find("wagner.io.csv.read: cannot open", 1, true))
    rmdir(d)
  end)

  it("builds the same model from files as from matrices, in each Q layout", function()
    local d = tmpdir()
    local ref = wg.model.modal { M = Mm, K = Kk, B = M.new { { 0.1, 0 }, { 0, 0.2 } }, k = ks, Q = qlist(2), bref = 0.5 }
    wg.io.csv.write(d .. "/M.csv", Mm)
    wg.io.csv.write(d .. "/K.csv", Kk)
    wg.io.csv.write(d .. "/B.csv", M.new { { 0.1, 0 }, { 0, 0.2 } })
    wg.io.csv.write(d .. "/Q.csv", M.hcat(table.unpack(qlist(2))))
    wg.io.csv.write(d .. "/k.csv", M.new(ks))
    local files = {}
    for i, Q in ipairs(qlist(2)) do
      files[i] = "q" .. i .. ".csv"
      wg.io.csv.write(d .. "/" .. files[i], Q)
    end
    local a = wg.model.from_csv { dir = d, M = "M.csv", K = "K.csv", B = "B.csv", Q = "Q.csv", k = "k.csv", bref = 0.5 }
    local b = wg.model.from_csv { dir = d, M = "M.csv", K = "K.csv", B = "B.csv", Q = files, k = ks, bref = 0.5 }
    local c = wg.model.from_csv { dir = d, M = "M.csv", K = "K.csv", B = "B.csv", Q = { [0.6] = "Q.csv" }, k = ks, bref = 0.5 }
    for _, k in ipairs { 0, 0.3, 1.9 } do
      assert.is_true(same(a:Q(k), ref:Q(k)) and same(b:Q(k), ref:Q(k)) and same(c:Q(k, 0.6), ref:Q(k)))
    end
    local M1, B1, K1 = a:matrices()
    local M0, B0, K0 = ref:matrices()
    assert.is_true(same(M1, M0) and same(B1, B0) and same(K1, K0))
    local ok, err = pcall(wg.model.from_csv, { dir = d, M = "M.csv", K = "K.csv", Q = "M.csv", k = ks, bref = 0.5 })
    assert.truthy(err:find("wagner.model.from_csv: Q holds 2x2 numbers, but 7 tables of 2x2 need 2x14 (real) or 2x28", 1, true))
    ok, err = pcall(wg.model.from_csv, { dir = d, M = "missing.csv", K = "K.csv", Q = "Q.csv", k = ks, bref = 0.5 })
    assert.truthy(err:find("wagner.model.from_csv: M: cannot open '" .. d .. "/missing.csv'", 1, true))
    ok, err = pcall(wg.model.from_csv, { dir = d, M = "M.csv", K = "K.csv", Q = "Q.csv", k = ks })
    assert.truthy(err:find("bref (the reference semi-chord of the reduced frequency, m) is required", 1, true))
    rmdir(d)
  end)
end)

describe("wagner.model.from_op4", function()
  local d = tmpdir()
  local mach = { 0.2, 0.6 }
  local QA, QB = qlist(2), qlist(2, 2)
  local ref = wg.model.modal { M = Mm, K = Kk, k = ks, mach = mach, Q = { QA, QB }, bref = 0.5 }
  local all = {}
  for _, Q in ipairs(QA) do all[#all + 1] = Q end
  for _, Q in ipairs(QB) do all[#all + 1] = Q end
  -- the same tables ordered k first (Mach inner)
  local korder = {}
  for i = 1, #ks do korder[#korder + 1] = QA[i]; korder[#korder + 1] = QB[i] end
  local pairs_list = { { "MHH", Mm }, { "KHH", Kk }, { "QHH", M.hcat(table.unpack(all)) },
                       { "QROWS", M.vcat(table.unpack(all)) }, { "QKORD", M.hcat(table.unpack(korder)) },
                       { "QM1", M.hcat(table.unpack(QA)) }, { "QM2", M.hcat(table.unpack(QB)) } }
  for i, Q in ipairs(all) do pairs_list[#pairs_list + 1] = { "Q" .. i, Q } end
  local file = d .. "/m.op4"
  wg.io.op4.write(file, pairs_list)

  it("reads the usual QHH layouts into the same model", function()
    local names = {}
    for i = 1, #all do names[i] = "Q" .. i end
    local variants = {
      wg.model.from_op4 { file = file, k = ks, mach = mach, bref = 0.5 },
      wg.model.from_op4 { file = file, Q = "QROWS", k = ks, mach = mach, bref = 0.5 },
      wg.model.from_op4 { file = file, Q = "QKORD", order = "k", k = ks, mach = mach, bref = 0.5 },
      wg.model.from_op4 { file = file, Q = { "QM1", "QM2" }, k = ks, mach = mach, bref = 0.5 },
      wg.model.from_op4 { file = file, Q = names, k = ks, mach = mach, bref = 0.5 },
    }
    for _, m in ipairs(variants) do
      for _, k in ipairs { 0, 0.35, 2 } do
        for _, ma in ipairs { 0.2, 0.45, 0.6 } do assert.is_true(same(m:Q(k, ma), ref:Q(k, ma))) end
      end
      local M1, B1 = m:matrices()
      assert.is_true(same(M1, Mm) and same(B1, M.zeros(2, 2)))
    end
  end)

  it("explains what is missing", function()
    local ok, err = pcall(wg.model.from_op4, { file = file, mach = mach, bref = 0.5 })
    assert.truthy(err:find("k (the reduced frequencies of the tables) is required", 1, true))
    ok, err = pcall(wg.model.from_op4, { file = file, K = "KXX", k = ks, mach = mach, bref = 0.5 })
    assert.truthy(err:find("wagner.model.from_op4: K: no matrix named KXX in '" .. file .. "' (it holds ", 1, true))
    ok, err = pcall(wg.model.from_op4, { file = file, B = "BHH", k = ks, mach = mach, bref = 0.5 })
    assert.truthy(err:find("B: no matrix named BHH", 1, true))
    ok, err = pcall(wg.model.from_op4, { file = file, k = ks, bref = 0.5 })
    assert.truthy(err:find("Q (QHH) is 2x28, but 7 tables of 2x2 need 2x14 (side by side) or 14x2 (stacked)", 1, true))
    ok, err = pcall(wg.model.from_op4, { file = file, Q = { "QM1" }, k = ks, mach = mach, bref = 0.5 })
    assert.truthy(err:find("Q lists 1 matrices", 1, true))
  end)
  teardown(function() rmdir(d) end)
end)

-- Issue 13: strings handed back by __index (a fresh string each time, with a full garbage
-- collection forced between accesses) must stay alive until the C side is done with them.
describe("names from __index proxies (issue 13)", function()
  -- a proxy whose fields are computed, never stored: every access builds a new string
  local function proxy(get, len)
    return setmetatable({}, {
      __index = function(_, k) collectgarbage(); return get(k) end,
      __len = function() return len end,
    })
  end

  it("wagner.io.op4.write keeps the names of {name, matrix} pairs", function()
    local d = tmpdir()
    local A, B = M.new { { 1, 2 }, { 3, 4 } }, M.new { { 5, 6, 7 } }
    local mats = { A, B }
    local pairs_ = {}
    for i = 1, 2 do
      pairs_[i] = proxy(function(k)
        if k == 1 then return string.format("M%dX%s", i, string.rep("Y", 3)) end
        if k == 2 then return mats[i] end
      end, 2)
    end
    wg.io.op4.write(d .. "/p.op4", pairs_)
    collectgarbage()
    local t, list = wg.io.op4.read(d .. "/p.op4")
    assert.same({ "M1XYYY", "M2XYYY" }, { list[1].name, list[2].name })
    assert.is_true(same(t.M1XYYY, A) and same(t.M2XYYY, B))
    rmdir(d)
  end)

  it("wagner.model.modal keeps names given through __index", function()
    local names = proxy(function(k)
      if k == 1 or k == 2 then return string.format("%s-%d", string.rep("coord", 4), k) end
    end, 2)
    local m = wg.model.modal { M = Mm, K = Kk, k = ks, Q = qlist(2), names = names }
    collectgarbage()
    assert.same({ "coordcoordcoordcoord-1", "coordcoordcoordcoord-2" }, wg.model.modal_table(m).names)
  end)
end)
