-- Matrices: construction, access, slicing, assembly, arithmetic and conversion, checked
-- against values worked out by hand; and the error message for each kind of bad input.
local wg = require "wagner"
local M = wg.mat

local function rows(A)
  return A:totable()
end

describe("construction", function()
  it("zeros, ones, eye have the asked shape and values", function()
    local Z = M.zeros(2, 3)
    assert.same({ 2, 3 }, { Z:size() })
    assert.same({ { 0, 0, 0 }, { 0, 0, 0 } }, rows(Z))
    assert.same({ { 1, 1 }, { 1, 1 }, { 1, 1 } }, rows(M.ones(3, 2)))
    assert.same({ { 1, 0, 0 }, { 0, 1, 0 } }, rows(M.eye(2, 3)))
    assert.same({ { 1, 0 }, { 0, 1 } }, rows(M.eye(2)))
    assert.is_true(M.zeros(2, 2, "complex"):is_complex())
    assert.same({ 0, 4 }, { M.zeros(0, 4):size() })
  end)

  it("builds from nested tables and flat lists", function()
    local A = M.new { { 1, 2, 3 }, { 4, 5, 6 } }
    assert.same({ 2, 3 }, { A:size() })
    assert.equal(6, A(2, 3))
    assert.equal(2, A:get(1, 2))
    local v = M.new { 7, 8, 9 }
    assert.same({ 3, 1 }, { v:size() })
    assert.equal(8, v(2))
    local r = M.row { 7, 8, 9 }
    assert.same({ 1, 3 }, { r:size() })
    assert.equal(9, r(3))
    assert.is_true(wg.mat { { 1 } } == M.new { { 1 } })
  end)

  it("makes a complex matrix when an element is complex", function()
    local Z = M.new { { 1, wg.complex(2, -3) } }
    assert.is_true(Z:is_complex())
    assert.equal(-3, Z(1, 2).im)
    assert.equal(1, Z(1, 1).re)
    assert.equal(0, Z(1, 1).im)
  end)

  it("diag, linspace", function()
    assert.same({ { 2, 0 }, { 0, 5 } }, rows(M.diag { 2, 5 }))
    assert.same({ { 2, 0 }, { 0, 5 } }, rows(M.diag(M.row { 2, 5 })))
    assert.same({ 1, 5 }, M.new { { 1, 2 }, { 3, 5 } }:diag():tolist())
    local v = M.linspace(0, 1, 5)
    assert.same({ 0, 0.25, 0.5, 0.75, 1 }, v:tolist())
    assert.equal(1, M.linspace(-3, 1, 7)(7))
    assert.same({ 4 }, M.linspace(2, 4, 1):tolist())
  end)

  it("random is reproducible with a seed and has the asked distribution", function()
    local A = M.random(50, 40, { seed = 7 })
    assert.is_true(A == M.random(50, 40, { seed = 7 }))
    assert.is_false(A == M.random(50, 40, { seed = 8 }))
    local lo, hi = A:min(), A:max()
    assert.is_true(lo > 0 and hi < 1)
    -- mean of 2000 uniforms: 0.5 +- 4 sigma (sigma = sqrt(1/12/2000) = 0.0065)
    assert.is_true(math.abs(A:sum() / 2000 - 0.5) < 0.026)
    local N = M.random(100, 100, { seed = 3, dist = "normal" })
    local mean = N:sum() / 1e4
    local var = (N - mean):epow(2):sum() / 1e4
    assert.is_true(math.abs(mean) < 0.04)     -- 4 sigma of 1/sqrt(1e4)
    assert.is_true(math.abs(var - 1) < 0.06)  -- 4 sigma of sqrt(2/1e4)
    local S = M.random(10, 10, { seed = 1, dist = "symmetric" })
    assert.is_true(S:min() < 0 and S:min() > -1)
    assert.is_true(M.random(3, 3, { kind = "complex", seed = 1 }):is_complex())
  end)
end)

describe("element access and slicing", function()
  local A
  before_each(function() A = M.new { { 1, 2, 3 }, { 4, 5, 6 }, { 7, 8, 9 } } end)

  it("set returns self and writes in place", function()
    assert.equal(A, A:set(2, 3, 60))
    assert.equal(60, A(2, 3))
    local v = M.new { 1, 2 }
    v:set(2, 20)
    assert.equal(20, v(2))
  end)

  it("row, col, sub copy; set_row, set_col, set_sub write", function()
    assert.same({ { 4, 5, 6 } }, rows(A:row(2)))
    assert.same({ { 3 }, { 6 }, { 9 } }, rows(A:col(3)))
    assert.same({ { 5, 6 }, { 8, 9 } }, rows(A:sub(2, 3, 2, 3)))
    local B = A:sub(1, 1, 1, 3)
    B:set(1, 1, 100)
    assert.equal(1, A(1, 1)) -- a copy, not a view
    A:set_row(1, M.row { 0, 0, 0 })
    A:set_col(3, M.new { -1, -2, -3 })
    assert.same({ { 0, 0, -1 }, { 4, 5, -2 }, { 7, 8, -3 } }, rows(A))
    A:set_sub(2, 1, M.new { { 10, 11 }, { 12, 13 } })
    assert.same({ { 0, 0, -1 }, { 10, 11, -2 }, { 12, 13, -3 } }, rows(A))
  end)

  it("hcat, vcat, block", function()
    local a, b = M.new { { 1 }, { 2 } }, M.new { { 3, 4 }, { 5, 6 } }
    assert.same({ { 1, 3, 4 }, { 2, 5, 6 } }, rows(M.hcat(a, b)))
    assert.same({ { 3, 4 }, { 5, 6 }, { 1, 2 } }, rows(M.vcat(b, M.row { 1, 2 })))
    local K = M.block { { M.eye(2), M.zeros(2, 1) }, { M.row { 7, 8 }, M.new { { 9 } } } }
    assert.same({ { 1, 0, 0 }, { 0, 1, 0 }, { 7, 8, 9 } }, rows(K))
  end)

  it("reshape is column-major; totable round-trips", function()
    local v = M.new { 1, 2, 3, 4, 5, 6 }
    assert.same({ { 1, 3, 5 }, { 2, 4, 6 } }, rows(v:reshape(2, 3)))
    assert.is_true(M.new(A:totable()) == A)
    assert.equal(9, #A)
  end)
end)

describe("arithmetic", function()
  local A = M.new { { 1, 2 }, { 3, 4 } }
  local B = M.new { { 0, 1 }, { 1, 0 } }

  it("matrix sum, difference, product, negation", function()
    assert.same({ { 1, 3 }, { 4, 4 } }, rows(A + B))
    assert.same({ { 1, 1 }, { 2, 4 } }, rows(A - B))
    assert.same({ { 2, 1 }, { 4, 3 } }, rows(A * B))
    assert.same({ { 3, 4 }, { 1, 2 } }, rows(B * A))
    assert.same({ { -1, -2 }, { -3, -4 } }, rows(-A))
    -- (2x3)(3x1) product by hand
    local P = M.new { { 1, 2, 3 }, { 4, 5, 6 } } * M.new { 1, 0, -1 }
    assert.same({ { -2 }, { -2 } }, rows(P))
  end)

  it("scalars", function()
    assert.same({ { 2, 4 }, { 6, 8 } }, rows(2 * A))
    assert.same({ { 2, 4 }, { 6, 8 } }, rows(A * 2))
    assert.same({ { 0.5, 1 }, { 1.5, 2 } }, rows(A / 2))
    assert.same({ { 11, 12 }, { 13, 14 } }, rows(A + 10))
    assert.same({ { 9, 8 }, { 7, 6 } }, rows(10 - A))
    local Z = wg.i * A
    assert.is_true(Z:is_complex())
    assert.equal(4, Z(2, 2).im)
    assert.equal(0, Z(2, 2).re)
  end)

  it("elementwise operations", function()
    assert.same({ { 0, 2 }, { 3, 0 } }, rows(A:emul(B)))
    assert.same({ { 1, 4 }, { 9, 16 } }, rows(A:epow(2)))
    assert.same({ { 1, 1 }, { 1, 1 } }, rows(A:ediv(A)))
    assert.same({ { 1, 0.25 }, { 1 / 9, 1 / 16 } }, rows(A:epow(-2)))
    local Z = M.new { { -4 } }:to_complex():epow(0.5)
    assert.is_true(math.abs(Z(1, 1).re) < 1e-15 and math.abs(Z(1, 1).im - 2) < 1e-15)
  end)

  it("complex products follow (a+bi)(c+di) = (ac-bd) + (ad+bc)i", function()
    local X = M.new { { wg.complex(1, 2) } }
    local Y = M.new { { wg.complex(3, -1) } }
    local P = (X * Y)(1, 1)
    assert.equal(5, P.re)
    assert.equal(5, P.im)
    -- conjugate transpose of a complex matrix
    local Z = M.new { { wg.complex(1, 1), 2 }, { 3, wg.complex(0, -1) } }
    local H = Z:h()
    assert.equal(-1, H(1, 1).im)
    assert.equal(3, H(1, 2).re)
    assert.equal(1, H(2, 2).im)
    assert.equal(1, Z:t()(1, 1).im)
  end)

  it("transpose, trace, sum, max, min, kron", function()
    local R = M.new { { 1, 2, 3 }, { 4, 5, 6 } }
    assert.same({ { 1, 4 }, { 2, 5 }, { 3, 6 } }, rows(R:t()))
    assert.equal(5, A:trace())
    assert.equal(21, R:sum())
    assert.same({ 6, 2, 3 }, { R:max() })
    assert.same({ 1, 1, 1 }, { R:min() })
    local K = M.kron(M.new { { 1, 2 } }, M.new { { 1 }, { 10 } })
    assert.same({ { 1, 2 }, { 10, 20 } }, rows(K))
    assert.is_true(A:kron(M.eye(1)) == A)
  end)

  it("close and maxdiff compare within a tolerance", function()
    local C = A + 1e-12
    assert.is_true(C:allclose(A, 1e-11))
    assert.is_false(C:allclose(A, 1e-14))
    assert.is_true(C:allclose(A, 0, 2e-12))
    assert.is_false(A == C)
    assert.is_true(math.abs(A:maxdiff(C) - 1e-12) < 1e-15)
  end)

  it("keeps the old name close for one release, with one deprecation warning", function()
    local src = os.getenv("WG_SOURCE_DIR") or "."
    local exe = os.getenv("WG_EXE") or (src .. "/build/wagner")
    local f = os.tmpname()
    local h = assert(io.open(f, "w"))
    h:write([[
      local M = require("wagner").mat
      local A = M.new { { 1, 2 }, { 3, 4 } }
      print(A:close(A + 1e-12, 1e-11), A:close(A + 1e-12, 1e-14), A:close(A, 0, 0))
    ]])
    h:close()
    local p = assert(io.popen(string.format("'%s' '%s' 2>&1", exe, f)))
    local out = p:read("a")
    p:close()
    os.remove(f)
    assert.truthy(out:find("true\tfalse\ttrue", 1, true), out)
    local n = 0
    for _ in out:gmatch("Matrix:close: warning: 'close' is deprecated, use 'allclose'") do n = n + 1 end
    assert.equal(1, n, out)
  end)
end)

describe("complex scalars", function()
  local z = wg.complex(3, 4)
  it("arithmetic identities", function()
    assert.equal(5, z:abs())
    assert.is_true(z * z:conj() == wg.complex(25, 0))
    assert.is_true(z + 1 == wg.complex(4, 4))
    assert.is_true(1 - z == wg.complex(-2, -4))
    assert.is_true(z / z == wg.complex(1, 0))
    assert.is_true(wg.i ^ 2 == wg.complex(-1, 0))
    assert.is_true(-z == wg.complex(-3, -4))
    local e = wg.complex(0, math.pi):exp() -- Euler: e^{i pi} = -1
    assert.is_true(math.abs(e.re + 1) < 1e-15 and math.abs(e.im) < 1e-15)
    local s = wg.complex(-4, 0):sqrt()
    assert.is_true(math.abs(s.im - 2) < 1e-15)
    local p = wg.polar(2, math.pi / 2)
    assert.is_true(math.abs(p.re) < 1e-15 and math.abs(p.im - 2) < 1e-15)
    assert.equal("3+4i", tostring(z))
    assert.equal("1-2i", tostring(wg.complex(1, -2)))
  end)
  it("is immutable", function()
    assert.error_matches(function() z.re = 1 end, "immutable")
  end)
end)

describe("printing", function()
  it("shows the values and truncates large matrices with the size", function()
    local s = tostring(M.new { { 1, 2 }, { 3, 4.5 } })
    assert.truthy(s:find("wagner.Matrix 2x2 real", 1, true))
    assert.truthy(s:find("4.5", 1, true))
    local big = tostring(M.zeros(120, 120))
    assert.truthy(big:find("120x120 real (showing 10x8)", 1, true))
    assert.truthy(big:find("110 more rows", 1, true))
    assert.truthy(tostring(M.zeros(0, 3)):find("(empty)", 1, true))
    assert.truthy(tostring(M.new { { wg.complex(1, -2) } }):find("1-2i", 1, true))
  end)
end)

describe("bad input raises a clear error", function()
  local A = M.new { { 1, 2 }, { 3, 4 } }
  local cases = {
    { "dimension mismatch in +", function() return A + M.zeros(3, 2) end,
      "Matrix:__add: operands are 2x2 and 3x2" },
    { "dimension mismatch in *", function() return A * M.zeros(3, 1) end,
      "Matrix:__mul: cannot multiply 2x2 by 3x1 (inner dimensions 2 and 3 differ)" },
    { "out-of-range index", function() return A(3, 1) end,
      "Matrix:__call: bad argument #1: row index 3 out of range [1, 2]" },
    { "non-integer index", function() return A:get(1.5, 1) end,
      "Matrix:get: bad argument #1: row index must be an integer, got 1.5" },
    { "single index on a matrix", function() return A:get(1) end, "a single index is for vectors" },
    { "negative size", function() return M.zeros(-1, 2) end,
      "wagner.mat.zeros: bad argument #1: row count must be in [0, 100000000], got -1" },
    { "non-integer size", function() return M.ones(2, 2.5) end,
      "wagner.mat.ones: bad argument #2: column count must be an integer, got 2.5" },
    { "ragged rows", function() return M.new { { 1, 2 }, { 3 } } end,
      "row 2 has 1 elements but row 1 has 2" },
    { "wrong element type", function() return M.new { { 1, "x" } } end,
      "element (1,2) must be a number or wagner.Complex, got string" },
    { "wrong argument type", function() return M.hcat(A, 3) end,
      "wagner.mat.hcat: bad argument #2: wagner.Matrix expected, got number" },
    { "complex into real", function() return A:set(1, 1, wg.i) end,
      "cannot store a complex value in a real matrix" },
    { "hcat row mismatch", function() return M.hcat(A, M.zeros(3, 1)) end,
      "matrix is 3x1 but argument #1 has 2 rows" },
    { "block height mismatch", function() return M.block { { A, M.zeros(3, 1) } } end,
      "block (1,2) is 3x1 but block (1,1) has 2 rows" },
    { "set_sub does not fit", function() return A:set_sub(2, 2, M.zeros(2, 2)) end,
      "a 2x2 block at (2,2) does not fit in a 2x2 matrix" },
    { "reshape count", function() return A:reshape(3, 1) end,
      "cannot reshape a 2x2 matrix (4 elements) to 3x1" },
    { "matrix / matrix", function() return A / A end, "use A:solve(B)" },
    { "division by zero", function() return A / 0 end, "division of a 2x2 matrix by zero" },
    { "elementwise division by zero", function() return A:ediv(M.zeros(2, 2)) end,
      "division by zero at element (1,1)" },
    { "real power of a negative number", function() return (-A):epow(0.5) end,
      "real power of a negative number: element (1,1) = -1 to the power 0.5" },
    { "unknown option", function() return M.random(2, 2, { sead = 1 }) end,
      "unknown option 'sead' (allowed: seed, dist, kind)" },
    { "bad kind", function() return M.zeros(2, 2, "quaternion") end,
      "kind must be \"real\" or \"complex\", got \"quaternion\"" },
    { "linspace NaN", function() return M.linspace(0 / 0, 1, 3) end, "start must be finite" },
    { "trace of non-square", function() return M.zeros(2, 3):trace() end,
      "Matrix:trace: bad self: square matrix expected, got 2x3" },
    { "max of complex", function() return M.zeros(1, 1, "complex"):max() end,
      "complex matrices are not ordered" },
    { "wrong self", function() return wg.Matrix.size(42) end,
      "Matrix:size: bad self: wagner.Matrix expected, got number" },
  }
  for _, c in ipairs(cases) do
    it(c[1], function()
      local ok, msg = pcall(c[2])
      assert.is_false(ok)
      assert.is_string(msg)
      assert.truthy(msg:find(c[3], 1, true), "message was: " .. tostring(msg))
    end)
  end
end)
