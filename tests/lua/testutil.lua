-- Small helpers shared by the specs (tests/lua is on the specs' package.path).
local M = {}

--- Runs scripts/<script> with the wagner executable (WG_EXE, WG_SOURCE_DIR from ctest) and the
-- argument string args, stderr merged into the output, progress lines off. Asserts that it
-- succeeded (the message carries the output) and returns the JSON object of its last line
-- when args has --json (else nil) and the whole output.
function M.run_script(script, args)
  local src = os.getenv("WG_SOURCE_DIR") or "."
  local exe = os.getenv("WG_EXE") or (src .. "/build/wagner")
  args = args or "--json"
  local p = assert(io.popen(string.format("WG_NO_PROGRESS=1 '%s' '%s/scripts/%s' %s 2>&1", exe, src, script, args)))
  local out = p:read("a")
  local ok = p:close()
  assert(ok, script .. " failed:\n" .. out)
  local j = args:find("--json", 1, true) and require("wagner.json").decode(out:match("([^\n]+)\n*$")) or nil
  return j, out
end

--- The largest real part among the eigenvalues of A, and the |imaginary part| of that eigenvalue.
function M.maxre(A)
  local w = A:eig()
  local mx, im = -math.huge, 0
  for i = 1, #w do
    local z = w(i)
    if z.re > mx then mx, im = z.re, math.abs(z.im) end
  end
  return mx, im
end

--- Rows of a CSV file with a header line, as tables keyed by the header's names; numbers are
-- converted, "nan" (no value) is left out, other text kept as strings.
function M.read_csv_rows(path)
  local f = assert(io.open(path, "r"))
  local head = {}
  for w in f:read("l"):gmatch("[^,]+") do head[#head + 1] = w end
  local rows = {}
  for line in f:lines() do
    local r, i = {}, 0
    for w in line:gmatch("[^,]+") do
      i = i + 1
      if w ~= "nan" then r[head[i]] = tonumber(w) or w end
    end
    rows[#rows + 1] = r
  end
  f:close()
  return rows
end

--- The quickstart's section (Hodges & Pierce parameters, quasi-steady aerodynamics C(k) = 1)
-- with density 2 so that q = V^2 and speeds are U*; its flutter boundary M.HP_UF comes from the
-- Routh-Hurwitz determinant of its characteristic quartic (tests/c/test_flutter.c bisects it to
-- 1e-14), independently of the solvers.
M.HP_UF = 0.937649312075
function M.hp_section()
  local wg = require "wagner"
  local Mt = wg.mat
  local mu, a, xa, r2, sig = 20, -0.2, 0.1, 0.24, 0.4
  local ca, cb = 0.5 + a, 0.5 - a
  local A0 = Mt { { 0, 1 }, { 0, -ca } }
  local A1 = Mt { { 2, 1 + 2 * cb }, { -2 * ca, cb * (1 - 2 * ca) } }
  local A2 = Mt { { 1, -a }, { -a, 1 / 8 + a * a } }
  return wg.model.polynomial {
    M = Mt { { 1, xa }, { xa, r2 } }, K = Mt { { sig ^ 2, 0 }, { 0, r2 } },
    Q = { -2 / mu * A0, -1 / mu * A1, -1 / mu * A2 }, bref = 1, rho = 2,
  }
end

--- The Hopf normal form x' = mu x - w y - x r^2, y' = w x + mu y - y r^2 (w = 2) as a Lua
-- system, with its analytic Jacobian when with_jac: the equilibrium 0 has eigenvalues
-- mu +- i w (Hopf at mu = 0, l1 < 0); for mu > 0 the LCO has radius sqrt(mu), period pi.
function M.hopf_nf(with_jac)
  local wg = require "wagner"
  return wg.system {
    nx = 2, params = { mu = -0.5, w = 2 }, names = { "x", "y" },
    f = function(_, x, p)
      local r2 = x[1] ^ 2 + x[2] ^ 2
      return { p.mu * x[1] - p.w * x[2] - x[1] * r2, p.w * x[1] + p.mu * x[2] - x[2] * r2 }
    end,
    jac = with_jac and function(_, x, p)
      local a, b = x[1], x[2]
      return { { p.mu - 3 * a * a - b * b, -p.w - 2 * a * b },
               { p.w - 2 * a * b, p.mu - a * a - 3 * b * b } }
    end or nil,
  }
end

return M
