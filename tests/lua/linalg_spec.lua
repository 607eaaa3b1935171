-- Linear algebra methods (det, inv, solve, lstsq, SVD family, norms, LU, QR, Cholesky,
-- eigenproblems, expm), checked against closed forms, known roots, residuals and defining
-- identities -- never against the code's own output; and the error message for each kind of
-- bad input.
local wg = require "wagner"
local M = wg.mat

local C = wg.complex
local I = C(0, 1)

-- max |A(i,j)|, by the lead's Matrix:maxdiff (independent of the code under test)
local function maxabs(A)
  return A:maxdiff(M.zeros(A:nrows(), A:ncols()))
end
local function small(A, tol)
  return maxabs(A) <= tol
end

-- A complex vector as a list of {re, im}, sorted by real then imaginary part.
local function sorted(w)
  local t = {}
  for i = 1, w:nrows() do
    local z = w(i)
    if type(z) == "number" then z = { re = z, im = 0 } end
    t[#t + 1] = { z.re, z.im }
  end
  table.sort(t, function(a, b)
    if a[1] ~= b[1] then return a[1] < b[1] end
    return a[2] < b[2]
  end)
  return t
end

-- |z| for a number or a wagner.Complex
local function cabs(z)
  if type(z) == "number" then return math.abs(z) end
  return math.sqrt(z.re ^ 2 + z.im ^ 2)
end

local function near(a, b, tol)
  return math.abs(a - b) <= tol
end

local function hilbert(n)
  local H = M.zeros(n, n)
  for i = 1, n do
    for j = 1, n do H:set(i, j, 1 / (i + j - 1)) end
  end
  return H
end

local function rand(m, n, seed, kind)
  return M.random(m, n, { seed = seed, dist = "symmetric", kind = kind })
end

describe("det, inv, solve", function()
  it("det of known matrices", function()
    assert.is_true(near(hilbert(4):det(), 1 / 6048000, 1e-12 / 6048000))
    assert.equal(-3, M.new { { 2, 1, 3 }, { 0, -3, 4 }, { 0, 0, 0.5 } }:det())
    assert.equal(-1, M.new { { 0, 1 }, { 1, 0 } }:det())
    assert.equal(0, M.new { { 1, 2 }, { 2, 4 } }:det())
    assert.equal("number", type(M.eye(3):det()))
    -- (1+i)(4-i) - 6 = -1 + 3i, returned as a wagner.Complex
    local d = M.new { { C(1, 1), 2 }, { 3, C(4, -1) } }:det()
    assert.is_true(wg.is_complex(d))
    assert.is_true(near(d.re, -1, 1e-14) and near(d.im, 3, 1e-14))
  end)

  it("inv(A) A = I, real and complex", function()
    local A = M.new { { 4, -2, 1 }, { 3, 6, -4 }, { 2, 1, 8 } }
    assert.is_true(small(A:inv() * A - M.eye(3), 1e-14))
    assert.is_true(M.new { { 2, 1 }, { 1, 1 } }:inv():allclose(M.new { { 1, -1 }, { -1, 2 } }, 0, 1e-15))
    local Z = rand(4, 4, 3, "complex")
    local X = Z:inv()
    assert.is_true(X:is_complex())
    assert.is_true(small(X * Z - M.eye(4), 1e-12))
  end)

  it("solve gives the known solution and a small residual", function()
    local A = M.new { { 3, 2, -1 }, { 2, -2, 4 }, { -1, 0.5, -1 } }
    local x = A:solve(M.new { 1, -2, 0 })
    assert.is_true(x:allclose(M.new { 1, -2, -2 }, 0, 1e-14))
    local Z, B = rand(5, 5, 11, "complex"), rand(5, 2, 12)
    local X = Z:solve(B)
    assert.same({ 5, 2 }, { X:size() })
    assert.is_true(X:is_complex())
    assert.is_true(small(Z * X - B, 1e-12))
  end)

  it("refuses bad input with a message naming the function, argument and sizes", function()
    local A = M.new { { 3, 2, -1 }, { 2, -2, 4 }, { -1, 0.5, -1 } }
    assert.has_error(function() A:solve(M.zeros(4, 1)) end,
      "Matrix:solve: bad argument #1: B has 4 rows but A is 3x3")
    assert.has_error(function() M.zeros(3, 4):solve(M.zeros(3, 1)) end,
      "Matrix:solve: bad self: square matrix expected, got 3x4")
    assert.has_error(function() M.new { { 1, 2 }, { 2, 4 } }:solve(M.new { 1, 1 }) end,
      "Matrix:solve: matrix is singular: U(2,2) is exactly zero (A is 2x2)")
    assert.has_error(function() A:solve(M.new { 1, 0 / 0, 0 }) end,
      "Matrix:solve: bad argument #1: matrix (3x1) has a NaN or Inf at (2,1)")
    assert.has_error(function() A:solve { 1, 2, 3 } end,
      "Matrix:solve: bad argument #1: wagner.Matrix expected, got table")
    assert.has_error(function() A.solve(3, A) end,
      "Matrix:solve: bad self: wagner.Matrix expected, got number")
    assert.has_error(function() M.zeros(2, 2):inv() end,
      "Matrix:inv: matrix is singular: U(1,1) is exactly zero (A is 2x2)")
    assert.has_error(function() M.zeros(2, 3):det() end,
      "Matrix:det: bad self: square matrix expected, got 2x3")
    assert.has_error(function() M.new { { 1, 1 / 0 }, { 0, 1 } }:inv() end,
      "Matrix:inv: bad self: matrix (2x2) has a NaN or Inf at (1,2)")
    assert.has_error(function() A:det(1) end, "Matrix:det: expected at most 0 arguments, got 1")
  end)
end)

describe("least squares", function()
  it("fits a line: the normal-equation solution 1.3 + 0.8 x", function()
    local A = M.new { { 1, 0 }, { 1, 1 }, { 1, 2 }, { 1, 3 } }
    local x, rank = A:lstsq(M.new { 1, 3, 2, 4 })
    assert.is_true(x:allclose(M.new { 1.3, 0.8 }, 0, 1e-14))
    assert.equal(2, rank)
    assert.is_true(math.type(rank) == "integer")
  end)

  it("satisfies A^H (A x - b) = 0 for a complex overdetermined system", function()
    local A, B = rand(7, 3, 21, "complex"), rand(7, 2, 22, "complex")
    local X, rank = A:lstsq(B)
    assert.equal(3, rank)
    assert.is_true(small(A:h() * (A * X - B), 1e-13))
  end)

  it("gives the minimum-norm solution of an underdetermined system", function()
    local x, rank = M.new { { 1, 2, 3 } }:lstsq(M.new { 14 })
    assert.is_true(x:allclose(M.new { 1, 2, 3 }, 0, 1e-14))
    assert.equal(1, rank)
    x, rank = M.new { { 1, 1 }, { 1, 1 } }:lstsq(M.new { 2, 2 })
    assert.is_true(x:allclose(M.new { 1, 1 }, 0, 1e-14))
    assert.equal(1, rank)
  end)

  it("rcond drops small singular values", function()
    local D = M.diag { 1, 1e-6 }
    local x, rank = D:lstsq(M.new { 1, 1 }, { rcond = 1e-3 })
    assert.equal(1, rank)
    assert.is_true(x:allclose(M.new { 1, 0 }, 0, 1e-15))
    local X0, r0 = D:lstsq(M.zeros(2, 0))
    assert.same({ 2, 0, 2 }, { X0:nrows(), X0:ncols(), r0 })
    assert.has_error(function() D:lstsq(M.new { 1, 1 }, { tol = 1 }) end,
      "Matrix:lstsq: unknown option 'tol' (allowed: rcond)")
    assert.has_error(function() D:lstsq(M.new { 1, 1 }, { rcond = "x" }) end,
      "Matrix:lstsq: option 'rcond' must be a number, got string")
    assert.has_error(function() D:lstsq(M.new { 1, 1, 1 }) end,
      "Matrix:lstsq: bad argument #1: B has 3 rows but A is 2x2")
  end)
end)

describe("SVD, pinv, rank, cond, norm", function()
  it("svals of [[3,0],[4,5]] are sqrt(45) and sqrt(5)", function()
    local s = M.new { { 3, 0 }, { 4, 5 } }:svals()
    assert.is_true(near(s(1), math.sqrt(45), 1e-14) and near(s(2), math.sqrt(5), 1e-14))
  end)

  local shapes = { { 5, 3, "real" }, { 3, 5, "real" }, { 4, 3, "complex" }, { 2, 4, "complex" } }
  for _, case in ipairs(shapes) do
    local m, n, kind = case[1], case[2], case[3]
    for _, econ in ipairs { false, true } do
      it(("reconstructs a %dx%d %s matrix (econ=%s)"):format(m, n, kind, tostring(econ)), function()
        local A = rand(m, n, 30 + m + n, kind)
        local U, s, V = A:svd { econ = econ }
        local r = math.min(m, n)
        local S = M.zeros(U:ncols(), V:ncols())
        for i = 1, r do S:set(i, i, s(i)) end
        assert.is_true(small(U * S * V:h() - A, 1e-13))
        assert.is_true(small(U:h() * U - M.eye(U:ncols()), 1e-13))
        assert.is_true(small(V:h() * V - M.eye(V:ncols()), 1e-13))
        assert.same({ m, econ and r or m }, { U:size() })
        assert.same({ n, econ and r or n }, { V:size() })
        for i = 1, r - 1 do assert.is_true(s(i) >= s(i + 1)) end
      end)
    end
  end

  it("pinv satisfies the four Penrose conditions (real and complex, rank 2)", function()
    local u1, v1 = M.new { 1, 2, 0, -1 }, M.row { 1, 0, 2 }
    local u2, v2 = M.new { 0, 1, 1, 3 }, M.row { -1, 1, 1 }
    for _, A in ipairs { u1 * v1 + u2 * v2, u1 * v1 + (u2 * I) * v2 } do
      local X = A:pinv()
      assert.same({ 3, 4 }, { X:size() })
      assert.is_true(small(A * X * A - A, 1e-13))
      assert.is_true(small(X * A * X - X, 1e-13))
      assert.is_true(small((A * X):h() - A * X, 1e-13))
      assert.is_true(small((X * A):h() - X * A, 1e-13))
      assert.equal(2, A:rank())
    end
    assert.is_true(M.diag { 1, 1e-6 }:pinv(1e-3):allclose(M.diag { 1, 0 }, 0, 1e-15))
    assert.has_error(function() M.eye(2):pinv(-1) end,
      "Matrix:pinv: bad argument #1: tol must be >= 0, got -1")
  end)

  it("rank of constructed matrices", function()
    local u, v = M.new { 1, 2, 3, 4 }, M.row { 1, -1, 2, 0 }
    assert.equal(1, (u * v):rank())
    assert.equal(0, M.zeros(3, 3):rank())
    assert.equal(4, hilbert(4):rank())
    assert.equal(1, M.diag { 1, 1e-6 }:rank(1e-3))
    assert.equal("integer", math.type(M.eye(2):rank()))
  end)

  it("cond(diag(1, 1e-6)) = 1e6, Inf when singular", function()
    assert.is_true(near(M.diag { 1, 1e-6 }:cond(), 1e6, 1e-6))
    assert.equal(math.huge, M.diag { 1, 0 }:cond())
  end)

  it("norms of [[1,-2],[3,4]]", function()
    local A = M.new { { 1, -2 }, { 3, 4 } }
    assert.equal(6, A:norm(1))
    assert.equal(7, A:norm("inf"))
    assert.equal(7, A:norm(math.huge))
    assert.equal(4, A:norm("max"))
    assert.is_true(near(A:norm("fro"), math.sqrt(30), 1e-15))
    -- A^T A = [[10,10],[10,20]]: largest eigenvalue 15 + sqrt(125)
    assert.is_true(near(A:norm(), math.sqrt(15 + math.sqrt(125)), 1e-14))
    assert.is_true(near(A:norm(2), A:norm(), 0))
    local z = M.new { 3 * I, C(4, 0) }
    assert.is_true(near(z:norm(), 5, 1e-15) and near(z:norm(1), 7, 1e-15))
    assert.has_error(function() A:norm(3) end,
      'Matrix:norm: bad argument #1: kind must be 1, 2, "inf", "fro" or "max", got 3')
    assert.has_error(function() A:norm("two") end,
      'Matrix:norm: bad argument #1: kind must be 1, 2, "inf", "fro" or "max", got "two"')
  end)
end)

describe("LU, QR, Cholesky", function()
  it("P A = L U with unit lower L and upper U", function()
    local cases = { M.new { { 1, 2, 3 }, { 4, 5, 6 }, { 7, 8, 10 } }, rand(4, 2, 41), rand(2, 5, 42),
      rand(4, 4, 43, "complex") }
    for _, A in ipairs(cases) do
      local L, U, P = A:lu()
      assert.is_true(small(P * A - L * U, 1e-14))
      assert.is_false(P:is_complex())
      assert.is_true(small(P:t() * P - M.eye(P:nrows()), 0))
      for i = 1, L:nrows() do
        for j = 1, L:ncols() do
          if j > i then assert.equal(0, cabs(L(i, j))) end
          if j == i then assert.equal(0, cabs(L(i, j) - 1)) end
          assert.is_true(cabs(L(i, j)) <= 1) -- partial pivoting
        end
      end
      for i = 1, U:nrows() do
        for j = 1, math.min(i - 1, U:ncols()) do assert.equal(0, cabs(U(i, j))) end
      end
    end
    -- partial pivoting on [[1,2],[3,4]] takes row 2 first
    local L, U, P = M.new { { 1, 2 }, { 3, 4 } }:lu()
    assert.is_true(P == M.new { { 0, 1 }, { 1, 0 } })
    assert.is_true(U:allclose(M.new { { 3, 4 }, { 0, 2 / 3 } }, 0, 1e-15))
    assert.is_true(L:allclose(M.new { { 1, 0 }, { 1 / 3, 1 } }, 0, 1e-15))
  end)

  it("A = Q R with orthonormal Q and upper R, full and economy", function()
    local cases = { rand(5, 3, 51), rand(3, 5, 52), rand(4, 4, 53, "complex"), rand(6, 2, 54, "complex") }
    for _, A in ipairs(cases) do
      for _, econ in ipairs { false, true } do
        local Q, R = A:qr { econ = econ }
        local m, n = A:size()
        local qc = econ and math.min(m, n) or m
        assert.same({ m, qc }, { Q:size() })
        assert.same({ qc, n }, { R:size() })
        assert.is_true(small(Q * R - A, 1e-14))
        assert.is_true(small(Q:h() * Q - M.eye(qc), 1e-14))
        for i = 2, qc do
          for j = 1, math.min(i - 1, n) do assert.equal(0, cabs(R(i, j))) end
        end
      end
    end
    assert.has_error(function() M.eye(2):qr { econ = 1 } end,
      "Matrix:qr: option 'econ' must be a boolean, got number")
    assert.has_error(function() M.eye(2):qr { economy = true } end,
      "Matrix:qr: unknown option 'economy' (allowed: econ)")
  end)

  it("chol of [[4,12,-16],[12,37,-43],[-16,-43,98]] is [[2,6,-8],[0,1,5],[0,0,3]]", function()
    local R = M.new { { 4, 12, -16 }, { 12, 37, -43 }, { -16, -43, 98 } }:chol()
    assert.is_true(R:allclose(M.new { { 2, 6, -8 }, { 0, 1, 5 }, { 0, 0, 3 } }, 0, 1e-14))
    -- Hermitian: A = R^H R for R = [[2, 1+i], [0, 3]]
    local Rz = M.new { { C(2, 0), C(1, 1) }, { 0, 3 } }
    assert.is_true((Rz:h() * Rz):chol():allclose(Rz, 0, 1e-14))
  end)

  it("refuses a matrix that is not positive definite, or not symmetric", function()
    assert.has_error(function() M.diag { 1, 1, -1 }:chol() end,
      "Matrix:chol: matrix is not positive definite (leading minor of order 3 is not positive)")
    assert.has_error(function() M.new { { 1, 2 }, { 2, 1 } }:chol() end,
      "Matrix:chol: matrix is not positive definite (leading minor of order 2 is not positive)")
    assert.error_matches(function() M.new { { 4, 1 }, { 0, 4 } }:chol() end,
      "^Matrix:chol: A is not symmetric")
    assert.has_error(function() M.zeros(2, 3):chol() end,
      "Matrix:chol: bad self: square matrix expected, got 2x3")
  end)
end)

describe("eigenproblems", function()
  it("eigh: values ascending, orthonormal vectors, residual", function()
    local A = M.new { { 2, 1 }, { 1, 2 } }
    local w, V = A:eigh()
    assert.is_false(w:is_complex())
    assert.is_true(w:allclose(M.new { 1, 3 }, 0, 1e-15))
    assert.is_true(small(A * V - V * M.diag(w), 1e-14))
    assert.is_true(small(V:t() * V - M.eye(2), 1e-14))
    local H = M.new { { C(2, 0), I }, { -1 * I, C(2, 0) } }
    local wh, Vh = H:eigh()
    assert.is_true(wh:allclose(M.new { 1, 3 }, 0, 1e-15))
    assert.is_true(small(H * Vh - Vh * M.diag(wh), 1e-14))
    assert.equal(1, select("#", A:eigh { vectors = false }))
  end)

  it("eigh refuses a non-symmetric matrix with the largest asymmetry", function()
    assert.has_error(function() M.new { { 1, 2 }, { 2.5, 1 } }:eigh() end,
      "Matrix:eigh: A is not symmetric: |A(1,2) - A(2,1)| = 0.5 exceeds 1e-12*max|A(i,j)| = 2.5e-12")
    assert.error_matches(function() M.new { { C(1, 1), 0 }, { 0, 1 } }:eigh() end, "not Hermitian")
    assert.has_error(function() M.eye(2):eigh { vector = false } end,
      "Matrix:eigh: unknown option 'vector' (allowed: vectors)")
  end)

  it("eig of the companion matrix of (x-1)(x-2)(x-3)(x-4) gives 1, 2, 3, 4", function()
    local A = M.new { { 10, -35, 50, -24 }, { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 } }
    local w = A:eig { vectors = false }
    assert.is_true(w:is_complex())
    for i, z in ipairs(sorted(w)) do
      assert.is_true(near(z[1], i, 1e-12) and near(z[2], 0, 1e-12))
    end
  end)

  it("eig of the companion matrix of (x-3)(x^2-2x+5) gives 3 and 1 +- 2i, with residuals", function()
    local A = M.new { { 5, -11, 15 }, { 1, 0, 0 }, { 0, 1, 0 } }
    local w, VR, VL = A:eig { left = true }
    local s = sorted(w)
    assert.is_true(near(s[1][1], 1, 1e-13) and near(s[1][2], -2, 1e-13))
    assert.is_true(near(s[2][1], 1, 1e-13) and near(s[2][2], 2, 1e-13))
    assert.is_true(near(s[3][1], 3, 1e-13) and near(s[3][2], 0, 1e-13))
    local D = M.diag(w)
    assert.is_true(small(A * VR - VR * D, 1e-13))
    assert.is_true(small(VL:h() * A - D * VL:h(), 1e-13))
    for j = 1, 3 do
      assert.is_true(near(VR:col(j):norm(), 1, 1e-14) and near(VL:col(j):norm(), 1, 1e-14))
    end
    assert.equal(2, select("#", A:eig()))
  end)

  it("eig of a complex matrix: residuals, and a triangular one's diagonal", function()
    local A = rand(6, 6, 71, "complex")
    local w, VR, VL = A:eig { left = true }
    local D = M.diag(w)
    assert.is_true(small(A * VR - VR * D, 1e-12))
    assert.is_true(small(VL:h() * A - D * VL:h(), 1e-12))
    local T = M.new { { C(1, 1), 2, 0.5 * I }, { 0, C(3, -1), 1 }, { 0, 0, -2 } }
    local s = sorted(T:eig())
    assert.is_true(near(s[1][1], -2, 1e-14) and near(s[2][1], 1, 1e-14) and near(s[2][2], 1, 1e-14))
    assert.is_true(near(s[3][1], 3, 1e-14) and near(s[3][2], -1, 1e-14))
  end)

  it("generalized: A x = lambda B x, with an infinite eigenvalue for a singular B", function()
    -- det(A - l B) = (2 - l) 3 - 1 = 5 - 3 l: one finite eigenvalue 5/3, one infinite
    local A, B = M.new { { 2, 1 }, { 1, 3 } }, M.new { { 1, 0 }, { 0, 0 } }
    local w, VR, VL, alpha, beta = A:geig(B)
    local s = sorted(w)
    assert.is_true(near(s[1][1], 5 / 3, 1e-14))
    assert.is_true(s[2][1] == math.huge or math.abs(s[2][1]) > 1e14)
    -- beta A VR = alpha B VR and beta u^H A = alpha u^H B, column by column
    assert.is_true(small(A * VR * M.diag(beta) - B * VR * M.diag(alpha), 1e-14))
    assert.is_true(small(M.diag(beta) * VL:h() * A - M.diag(alpha) * VL:h() * B, 1e-14))
    -- a general complex pencil with a rank-3 B
    local Az, Bz = rand(4, 4, 81, "complex"), rand(4, 4, 82, "complex")
    Bz:set_col(4, Bz:col(1) * 0.5 - Bz:col(2))
    local w4, R4, L4, a4, b4 = Az:geig(Bz)
    assert.is_true(small(Az * R4 * M.diag(b4) - Bz * R4 * M.diag(a4), 1e-12))
    assert.is_true(small(M.diag(b4) * L4:h() * Az - M.diag(a4) * L4:h() * Bz, 1e-12))
    local ninf = 0
    for i = 1, 4 do
      if cabs(b4(i)) < 1e-13 then ninf = ninf + 1 end
      assert.is_true(near(R4:col(i):norm(), 1, 1e-14))
    end
    assert.equal(1, ninf)
    assert.equal(4, w4:nrows())
  end)

  it("A:eig(B) is the generalized problem; B = I gives the standard eigenvalues", function()
    local A = M.new { { 1, 2 }, { 3, 4 } }
    local w, VR = A:eig(M.eye(2))
    local s = sorted(w)
    assert.is_true(near(s[1][1], (5 - math.sqrt(33)) / 2, 1e-14))
    assert.is_true(near(s[2][1], (5 + math.sqrt(33)) / 2, 1e-14))
    assert.is_true(small(A * VR - VR * M.diag(w), 1e-13))
    assert.equal(3, select("#", A:eig(M.eye(2), { left = true })))
    assert.equal(1, select("#", A:eig(M.eye(2), { vectors = false })))
    local n = select("#", A:geig(M.eye(2), { left = false }))
    assert.equal(5, n)
    assert.is_nil(select(3, A:geig(M.eye(2), { left = false })))
  end)

  it("refuses bad input", function()
    local A = M.eye(3)
    assert.has_error(function() A:eig(M.eye(2)) end,
      "Matrix:eig: bad argument #1: B is 2x2 but A is 3x3")
    assert.has_error(function() A:eig(3) end,
      "Matrix:eig: bad argument #1: matrix B or options table expected, got number")
    assert.has_error(function() A:eig { right = true } end,
      "Matrix:eig: unknown option 'right' (allowed: left, vectors)")
    assert.has_error(function() A:eig { left = true, vectors = false } end,
      "Matrix:eig: options left = true and vectors = false contradict each other")
    assert.has_error(function() M.zeros(2, 3):eig() end,
      "Matrix:eig: bad self: square matrix expected, got 2x3")
    assert.has_error(function() M.new { { 0 / 0 } }:eig() end,
      "Matrix:eig: bad self: matrix (1x1) has a NaN or Inf at (1,1)")
    assert.has_error(function() A:geig() end,
      "Matrix:geig: bad argument #1: wagner.Matrix expected, got no value")
    assert.has_error(function() A:geig(M.new { { 1, 0, 0 }, { 0, 1 / 0, 0 }, { 0, 0, 1 } }) end,
      "Matrix:geig: bad argument #1: matrix (3x3) has a NaN or Inf at (2,2)")
  end)
end)

describe("expm", function()
  it("of a rotation generator is the rotation, over every Pade degree and with squaring", function()
    for _, t in ipairs { 1e-3, 0.2, 0.9, 2, 5, 10, 100 } do
      local E = M.new { { 0, -t }, { t, 0 } }:expm()
      local R = M.new { { math.cos(t), -math.sin(t) }, { math.sin(t), math.cos(t) } }
      assert.is_true(E:allclose(R, 0, 1e-13 * math.max(1, t)))
    end
  end)

  it("of a nilpotent matrix is the finite series I + N + N^2/2", function()
    local N = M.new { { 0, 1, 2 }, { 0, 0, 3 }, { 0, 0, 0 } }
    assert.is_true(N:expm():allclose(M.eye(3) + N + N * N * 0.5, 0, 1e-14))
  end)

  it("of a diagonal matrix is exp of the diagonal", function()
    local E = M.diag { 1, -2, 7 }:expm()
    assert.is_true(E:allclose(M.diag { math.exp(1), math.exp(-2), math.exp(7) }, 1e-14, 0))
  end)

  it("expm(A) expm(-A) = I, real and complex", function()
    for _, kind in ipairs { "real", "complex" } do
      local A = rand(5, 5, 91, kind) * 2
      assert.is_true(small(A:expm() * (A * -1):expm() - M.eye(5), 1e-12))
    end
  end)

  it("of the Moler-Van Loan matrix (norm 113, five squarings)", function()
    -- eigenvalues -1 (vector (1,2)) and -17 (vector (3,4))
    local e1, e17 = math.exp(-1), math.exp(-17)
    local E = M.new { { -49, 24 }, { -64, 31 } }:expm()
    local X = M.new { { -2 * e1 + 3 * e17, 1.5 * e1 - 1.5 * e17 },
                      { -4 * e1 + 4 * e17, 3 * e1 - 2 * e17 } }
    assert.is_true(E:allclose(X, 0, 1e-12))
  end)

  it("complex: exp(i t J) = cosh(t) I + i sinh(t) J", function()
    local t = 20
    local J = M.new { { 0, -1 }, { 1, 0 } }
    local E = (J * (I * t)):expm()
    assert.is_true(E:allclose(M.eye(2) * math.cosh(t) + J * (I * math.sinh(t)), 0, 1e-13 * math.cosh(t)))
    assert.is_true(wg.mat.expm(J * (I * t)):allclose(E, 0, 0))
  end)

  it("refuses bad input", function()
    assert.has_error(function() M.zeros(2, 3):expm() end,
      "Matrix:expm: bad self: square matrix expected, got 2x3")
    assert.has_error(function() wg.mat.expm(M.zeros(2, 3)) end,
      "wagner.mat.expm: bad argument #1: square matrix expected, got 2x3")
    assert.has_error(function() wg.mat.expm("A") end,
      "wagner.mat.expm: bad argument #1: wagner.Matrix expected, got string")
    assert.has_error(function() M.new { { 1000 } }:expm() end,
      "Matrix:expm: the matrix exponential overflows (||A||_1 = 1e+03)")
    assert.has_error(function() M.new { { 1 / 0 } }:expm() end,
      "Matrix:expm: bad self: matrix (1x1) has a NaN or Inf at (1,1)")
  end)
end)

describe("blas_threads", function()
  it("sets and reads the OpenBLAS thread count", function()
    local n0 = wg.mat.blas_threads()
    assert.equal("integer", math.type(n0))
    assert.equal(1, wg.mat.blas_threads(1))
    assert.equal(1, wg.mat.blas_threads())
    wg.mat.blas_threads(n0)
    assert.has_error(function() wg.mat.blas_threads(0) end,
      "wagner.mat.blas_threads: bad argument #1: thread count must be in [1, 1024], got 0")
    assert.has_error(function() wg.mat.blas_threads(2.5) end,
      "wagner.mat.blas_threads: bad argument #1: thread count must be an integer, got 2.5")
  end)
end)
