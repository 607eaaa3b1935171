-- Gaussian RBF networks (wagner.rbf): checked against analytic functions (the network must
-- interpolate and approximate them), against properties the mathematics guarantees (nested
-- least squares cannot increase the OLS error; normalisation makes the fit invariant to affine
-- changes of units), against the network formula evaluated by hand from the exported parts, and
-- the file format round trip bit for bit. Every argument error is checked with its function
-- name and argument number.
local wg = require "wagner"

local pi = math.pi

-- deterministic uniform numbers in [0, 1)
local function lcg(seed)
  local s = seed
  return function()
    s = (s * 6364136223846793005 + 1442695040888963407) & 0x7fffffffffffffff
    return (s >> 11) / 2 ^ 52
  end
end

local function f2(a, b) return math.sin(a) * math.cos(b) end

-- n samples of f2 on [-pi, pi]^2: X n x 2, Y n x 1
local function data2(n, seed)
  local r = lcg(seed)
  local X, Y = wg.mat.zeros(n, 2), wg.mat.zeros(n, 1)
  for i = 1, n do
    local a, b = (2 * r() - 1) * pi, (2 * r() - 1) * pi
    X:set(i, 1, a)
    X:set(i, 2, b)
    Y:set(i, 1, f2(a, b))
  end
  return X, Y
end

local function errmsg(f, ...)
  local ok, e = pcall(f, ...)
  assert.is_false(ok, "expected an error")
  return tostring(e)
end

-- asserts that calling f(...) raises an error containing every plain substring in `parts`
local function refuses(parts, f, ...)
  local e = errmsg(f, ...)
  for _, p in ipairs(parts) do
    assert.truthy(e:find(p, 1, true), "message '" .. e .. "' lacks '" .. p .. "'")
  end
end

-- max |P - Y| and RMS over all entries
local function errs(P, Y)
  local mx, s = 0, 0
  for i = 1, Y:nrows() do
    for k = 1, Y:ncols() do
      local d = math.abs(P(i, k) - Y(i, k))
      mx = math.max(mx, d)
      s = s + d * d
    end
  end
  return mx, math.sqrt(s / (Y:nrows() * Y:ncols()))
end

describe("wagner.rbf.train", function()
  it("the regularization network (one centre per sample) interpolates its training data", function()
    -- 60 scattered samples of two outputs: distinct points make the Gaussian matrix positive
    -- definite, so the network interpolates; the xGELSD solve leaves rounding-level residuals
    -- (measured ~1e-14), the tolerance 1e-8 relative leaves room for its conditioning (~1e8)
    local r = lcg(11)
    local n = 60
    local X, Y = wg.mat.zeros(n, 2), wg.mat.zeros(n, 2)
    for i = 1, n do
      local a, b = 4 * r() - 2, 4 * r() - 2
      X:set(i, 1, a)
      X:set(i, 2, b)
      Y:set(i, 1, math.exp(-0.25 * (a * a + b * b)) + 0.2 * a * b)
      Y:set(i, 2, math.sin(a) * math.cos(0.7 * b))
    end
    local net = wg.rbf.train(X, Y)
    local info = net:info()
    assert.equal(n, info.centres)
    assert.equal(n, info.samples)
    assert.equal("all", info.method)
    assert.equal(2, info.s)
    assert.equal(2, info.l)
    local mx = errs(net:eval_many(X), Y)
    assert.is_true(mx < 1e-8, "max interpolation error " .. mx)
    assert.is_true(info.train_rms < 1e-8)
    -- one point through :eval, as a list and as a vector
    local y = net:eval { X(7, 1), X(7, 2) }
    assert.is_true(math.abs(y[1] - Y(7, 1)) < 1e-8 and math.abs(y[2] - Y(7, 2)) < 1e-8)
    local ym = net:eval(wg.mat { { X(7, 1) }, { X(7, 2) } })
    assert.equal(2, ym:nrows())
    assert.equal(1, ym:ncols())
    assert.equal(y[1], ym(1, 1))
    assert.equal(y[2], ym(2, 1))
  end)

  it("evaluates the Gaussian network formula with the documented normalisation and spread", function()
    -- y = ymu + ysc sum_j w_j exp(-|xn - c_j|^2 / (2 sigma^2)), xn = (x - xmu) / xsc with
    -- population mean/std of the data (computed here independently), sigma = d_max/sqrt(2 m)
    local X = wg.mat { { 0, 0 }, { 3, 4 }, { 1, 0 }, { 2, 1 }, { 0.5, 2 } }
    local Y = wg.mat { { 1 }, { -1 }, { 0.5 }, { 2 }, { 0 } }
    local net = wg.rbf.train(X, Y, { method = "all" })
    local n, mu, sd = 5, { 0, 0 }, { 0, 0 }
    for d = 1, 2 do
      for i = 1, n do mu[d] = mu[d] + X(i, d) / n end
      for i = 1, n do sd[d] = sd[d] + (X(i, d) - mu[d]) ^ 2 / n end
      sd[d] = math.sqrt(sd[d])
    end
    local ymu, ysd = 0, 0
    for i = 1, n do ymu = ymu + Y(i, 1) / n end
    for i = 1, n do ysd = ysd + (Y(i, 1) - ymu) ^ 2 / n end
    ysd = math.sqrt(ysd)
    -- d_max between normalised samples
    local dmax = 0
    for i = 1, n do
      for j = i + 1, n do
        local d2 = ((X(i, 1) - X(j, 1)) / sd[1]) ^ 2 + ((X(i, 2) - X(j, 2)) / sd[2]) ^ 2
        dmax = math.max(dmax, math.sqrt(d2))
      end
    end
    local info = net:info()
    assert.near(dmax, info.dmax, 1e-14 * dmax)
    assert.near(dmax / math.sqrt(2 * n), info.sigma, 1e-14)
    local W = net:weights()
    assert.equal(n, W:nrows())
    local x = { 1.7, 0.9 }
    local t = 0
    for j = 1, n do
      local c = net:centre(j)
      assert.near(X(j, 1), c[1], 1e-14)
      assert.near(X(j, 2), c[2], 1e-14)
      local r2 = ((x[1] - c[1]) / sd[1]) ^ 2 + ((x[2] - c[2]) / sd[2]) ^ 2
      t = t + W(j, 1) * math.exp(-r2 / (2 * info.sigma ^ 2))
    end
    assert.near(ymu + ysd * t, net:eval(x)[1], 1e-13)
    local C = net:centres()
    assert.equal(n, C:nrows())
    assert.equal(2, C:ncols())
    assert.near(X(4, 2), C(4, 2), 1e-14)
    -- a bias adds a row to the weights; sigma given directly overrides the rule
    local nb = wg.rbf.train(X, Y, { bias = true, sigma = 0.8 })
    assert.equal(n + 1, nb:weights():nrows())
    assert.equal(0.8, nb:info().sigma)
    assert.is_true(nb:info().bias)
    -- sigma_scale multiplies the rule
    local ns = wg.rbf.train(X, Y, { sigma_scale = 2.5 })
    assert.near(2.5 * dmax / math.sqrt(2 * n), ns:info().sigma, 1e-14)
  end)

  it("approximates sin(x1) cos(x2) on held-out points", function()
    local X, Y = data2(400, 3)
    local Xv, Yv = data2(1000, 5)
    -- OLS, 100 centres, spread 3x the rule: the Gaussian fit of an analytic function converges
    -- fast with the centre density; measured max error 1.8e-4 on 1000 fresh points, amplitude
    -- 1: the bound 2e-3 is a tenfold margin and still a real approximation check
    local net = wg.rbf.train(X, Y, { method = "ols", centres = 100, sigma_scale = 3 })
    local mx, rms = errs(net:eval_many(Xv), Yv)
    assert.is_true(mx < 2e-3, "OLS held-out max error " .. mx)
    assert.is_true(rms < 2e-4, "OLS held-out rms " .. rms)
    -- the default spread (too narrow here, see docs/methods/rbf.md) still approximates:
    -- regularization network, measured rms 0.052; bound 0.1 (10 % of the amplitude)
    local all = wg.rbf.train(X, Y)
    local _, rms_all = errs(all:eval_many(Xv), Yv)
    assert.is_true(rms_all < 0.1, "ALL held-out rms " .. rms_all)
    assert.is_true(rms < rms_all)
  end)

  it("records the OLS error against centre count: it never increases", function()
    local X, Y = data2(300, 7)
    local net = wg.rbf.train(X, Y, { method = "ols", centres = 60 })
    local curve = net:error_curve()
    assert.equal(60, #curve)
    -- residual of least squares on nested regressor sets cannot grow (rounding allowance)
    for k = 2, 60 do
      assert.equal(k, curve[k].centres)
      assert.is_true(curve[k].train_rms <= curve[k - 1].train_rms * (1 + 1e-10),
        "k = " .. k .. ": " .. curve[k].train_rms .. " > " .. curve[k - 1].train_rms)
    end
    -- one centre cannot do worse than predicting the mean: rms(y - mean y) (computed here)
    local n, m, s = 300, 0, 0
    for i = 1, n do m = m + Y(i, 1) / n end
    for i = 1, n do s = s + (Y(i, 1) - m) ^ 2 / n end
    assert.is_true(curve[1].train_rms <= math.sqrt(s))
    assert.is_true(curve[60].train_rms < 0.05 * curve[1].train_rms)
    -- the last point is the final fit (lambda = 0), the same least squares by another route
    assert.near(net:info().train_rms, curve[60].train_rms, 1e-9 * curve[60].train_rms)
    assert.equal(curve[10].train_rms, net:train_error(10))
    -- other methods record only k = m
    local km = wg.rbf.train(X, Y, { method = "kmeans", centres = 20 })
    assert.is_nil(km:train_error(5))
    assert.equal(km:info().train_rms, km:train_error(20))
    local c = km:error_curve()
    assert.equal(1, #c)
    assert.equal(20, c[1].centres)
  end)

  it("is invariant to affine changes of units (normalisation inside the network)", function()
    local X, Y = data2(150, 9)
    local Xv = data2(50, 10)
    -- x1' = 1000 x1 + 5, x2' = 0.01 x2 - 3, y' = -40 y + 7
    local function sx(A)
      local B = wg.mat.zeros(A:nrows(), 2)
      for i = 1, A:nrows() do
        B:set(i, 1, 1000 * A(i, 1) + 5)
        B:set(i, 2, 0.01 * A(i, 2) - 3)
      end
      return B
    end
    local Y2 = wg.mat.zeros(150, 1)
    for i = 1, 150 do Y2:set(i, 1, -40 * Y(i, 1) + 7) end
    for _, meth in ipairs { "all", "random", "kmeans", "ols" } do
      local o = { method = meth, centres = meth ~= "all" and 40 or nil, seed = 4 }
      local a = wg.rbf.train(X, Y, o)
      local b = wg.rbf.train(sx(X), Y2, o)
      assert.near(a:info().sigma, b:info().sigma, 1e-12 * a:info().sigma)
      local Pa, Pb = a:eval_many(Xv), b:eval_many(sx(Xv))
      local scale = 0
      for i = 1, 50 do scale = math.max(scale, math.abs(Pa(i, 1))) end
      for i = 1, 50 do
        -- same normalised prediction: (y' - 7) / -40 = y, to rounding times the conditioning
        assert.near(Pa(i, 1), (Pb(i, 1) - 7) / -40, 1e-8 * math.max(scale, 1), meth)
      end
    end
    -- without normalisation the spread lives in raw units, and the scaled fit differs
    local a = wg.rbf.train(X, Y, { normalize = false })
    local b = wg.rbf.train(sx(X), Y2, { normalize = false })
    assert.is_true(math.abs(a:info().sigma - b:info().sigma) > 1)
  end)

  it("accepts Lua lists of rows and a number for a one-input network", function()
    local X, Y = {}, {}
    for i = 1, 9 do
      X[i] = (i - 1) * 0.25
      Y[i] = { math.sin(X[i]), X[i] ^ 2 }
    end
    local net = wg.rbf.train(X, Y)
    assert.equal(1, net:info().s)
    local y = net:eval(0.5) -- a training point
    assert.near(math.sin(0.5), y[1], 1e-10)
    assert.near(0.25, y[2], 1e-10)
    local P = net:eval_many { 0.5, 1.0 }
    assert.near(1.0, P(2, 2), 1e-10)
    assert.equal(0, net:eval_many(wg.mat.zeros(0, 1)):nrows())
  end)

  it("Tikhonov regularisation shrinks the weights", function()
    local X, Y = data2(100, 12)
    local n0 = wg.rbf.train(X, Y):info()
    local n1 = wg.rbf.train(X, Y, { lambda = 1e-6 }):info()
    local n2 = wg.rbf.train(X, Y, { lambda = 1e-2 }):info()
    assert.is_true(n1.weight_norm < n0.weight_norm)
    assert.is_true(n2.weight_norm < n1.weight_norm)
    assert.is_true(n2.train_rms > n1.train_rms) -- and pays for it in training error
    assert.equal(1e-2, n2.lambda)
  end)

  it("draws random and k-means centres reproducibly from the seed", function()
    local X, Y = data2(80, 13)
    for _, meth in ipairs { "random", "kmeans" } do
      local a = wg.rbf.train(X, Y, { method = meth, centres = 10, seed = 42 })
      local b = wg.rbf.train(X, Y, { method = meth, centres = 10, seed = 42 })
      local c = wg.rbf.train(X, Y, { method = meth, centres = 10, seed = 43 })
      assert.same(a:centre(3), b:centre(3))
      local differ = false
      for j = 1, 10 do
        local p, q = a:centre(j), c:centre(j)
        if p[1] ~= q[1] or p[2] ~= q[2] then differ = true end
      end
      assert.is_true(differ, meth)
    end
  end)

  it("prints a summary", function()
    local X, Y = data2(30, 14)
    local s = tostring(wg.rbf.train(X, Y, { method = "ols", centres = 8, bias = true }))
    assert.truthy(s:find("wagner.RBF ols: 2 inputs -> 1 output, 8 centres (30 samples) + bias", 1, true), s)
  end)
end)

describe("wagner.rbf.centre_sweep", function()
  local X, Y = data2(400, 3)
  local Xv, Yv = data2(1000, 5)
  it("reports the error against the centre count, falling as centres are added", function()
    for _, meth in ipairs { "kmeans", "random", "ols" } do
      local rows = wg.rbf.centre_sweep(X, Y, { counts = { 5, 10, 20, 40, 80, 160 }, method = meth,
        Xval = Xv, Yval = Yv, sigma_scale = 3, seed = 2 })
      assert.equal(6, #rows)
      for i, r in ipairs(rows) do
        assert.equal(({ 5, 10, 20, 40, 80, 160 })[i], r.centres)
        assert.equal(3, r.sigma_scale)
        if i > 1 then
          -- measured: each doubling divides the held-out error by 1.3 .. 30
          assert.is_true(r.val_rms < rows[i - 1].val_rms, meth .. " " .. r.centres)
          assert.is_true(r.train_rms < rows[i - 1].train_rms, meth .. " " .. r.centres)
        end
      end
      -- from 5 to 160 centres: from ~0.5 (no fit) to < 1e-3 of the amplitude
      assert.is_true(rows[1].val_rms > 0.3)
      assert.is_true(rows[6].val_rms < 1e-3, meth .. " " .. rows[6].val_rms)
    end
  end)

  it("matches the networks trained one by one, and can keep them", function()
    local rows = wg.rbf.centre_sweep(X, Y, { counts = { 12, 30 }, method = "kmeans", seed = 9, keep = true })
    local n = wg.rbf.train(X, Y, { method = "kmeans", centres = 30, seed = 9 })
    assert.equal(n:info().train_rms, rows[2].train_rms)
    assert.is_nil(rows[2].val_rms)
    assert.equal(30, rows[2].net:info().centres)
    assert.equal(n:eval { 0.1, 0.2 }[1], rows[2].net:eval { 0.1, 0.2 }[1])
  end)

  it("sweeps spread factors too", function()
    local rows = wg.rbf.centre_sweep(X, Y, { counts = { 40 }, sigma_scales = { 1, 3 }, method = "ols",
      Xval = Xv, Yval = Yv })
    assert.equal(2, #rows)
    assert.equal(1, rows[1].sigma_scale)
    assert.equal(3, rows[2].sigma_scale)
    assert.near(3 * rows[1].sigma, rows[2].sigma, 1e-12)
    -- the known issue: the rule's spread is too narrow for this smooth map
    assert.is_true(rows[2].val_rms < 0.5 * rows[1].val_rms)
  end)
end)

describe("RBF serialisation", function()
  local X, Y = data2(60, 21)
  local Y2 = wg.mat.zeros(60, 2)
  for i = 1, 60 do
    Y2:set(i, 1, Y(i, 1))
    Y2:set(i, 2, X(i, 1) * X(i, 2) + 1e3)
  end
  local probe = data2(40, 22)

  local function same_predictions(a, b)
    local Pa, Pb = a:eval_many(probe), b:eval_many(probe)
    for i = 1, Pa:nrows() do
      for k = 1, Pa:ncols() do
        if Pa(i, k) ~= Pb(i, k) then return false end
      end
    end
    return true
  end

  it("to_table gives the documented fields and from_table rebuilds the same network", function()
    local net = wg.rbf.train(X, Y2, { method = "ols", centres = 15, bias = true, lambda = 1e-6 })
    local t = net:to_table()
    assert.equal("wagner-rbf", t.format)
    assert.equal(1, t.version)
    assert.equal(2, t.s)
    assert.equal(2, t.l)
    assert.equal(15, t.m)
    assert.equal(60, t.nsamples)
    assert.is_true(t.bias)
    assert.equal("ols", t.method)
    assert.equal(2 * 15, #t.centres)
    assert.equal(16 * 2, #t.weights)
    assert.equal(2, #t.xmu)
    assert.equal(2, #t.ysc)
    assert.equal(15, #t.train_errors)
    local info = net:info()
    assert.equal(info.sigma, t.sigma)
    assert.equal(info.rank, t.rank)
    local back = wg.rbf.from_table(t)
    assert.is_true(same_predictions(net, back))
    assert.same(net:info(), back:info())
    assert.same(net:error_curve(), back:error_curve())
  end)

  it("save -> load gives identical predictions, bit for bit, for every method", function()
    local path = os.tmpname()
    for _, o in ipairs {
      {}, { bias = true }, { method = "random", centres = 20, seed = 5 },
      { method = "kmeans", centres = 25, lambda = 1e-4 }, { method = "ols", centres = 30, sigma_scale = 2 },
    } do
      local net = wg.rbf.train(X, Y2, o)
      net:save(path, { source = "sin cos", speeds = { 1.5, 2.25 }, dt = 0.1 })
      local back, meta = wg.rbf.load(path)
      assert.is_true(same_predictions(net, back), o.method or "all")
      assert.same(net:to_table(), back:to_table())
      assert.equal("sin cos", meta.source)
      assert.same({ 1.5, 2.25 }, meta.speeds)
      assert.equal(0.1, meta.dt)
    end
    -- without metadata: an empty table
    local net = wg.rbf.train(X, Y)
    net:save(path)
    local _, meta = wg.rbf.load(path)
    assert.same({}, meta)
    local f = assert(io.open(path))
    local text = f:read("a")
    f:close()
    assert.truthy(text:find('"format":"wagner-rbf"', 1, true))
    assert.truthy(text:find('"version":1', 1, true))
    os.remove(path)
  end)

  it("from_table refuses a wrong format or version, wrong sizes, bad values and unknown fields", function()
    local net = wg.rbf.train(X, Y2, { method = "kmeans", centres = 10 })
    local function with(k, v)
      local t = net:to_table()
      t[k] = v
      return t
    end
    local F = "wagner.rbf.from_table: RBF table: "
    refuses({ F, "version 2 is newer than this engine reads (up to 1)" }, wg.rbf.from_table, with("version", 2))
    refuses({ F, "field 'version' = 0" }, wg.rbf.from_table, with("version", 0))
    refuses({ F, "field 'version' must be an integer" }, wg.rbf.from_table, with("version", "1"))
    refuses({ F, "field 'format' must be \"wagner-rbf\", got \"wagner-narx\"" }, wg.rbf.from_table,
      with("format", "wagner-narx"))
    refuses({ F, "field 'format'" }, wg.rbf.from_table, with("format", nil))
    refuses({ F, "unknown field 'sigmaa'" }, wg.rbf.from_table, with("sigmaa", 1))
    refuses({ F, "field 's' is missing" }, wg.rbf.from_table, with("s", nil))
    refuses({ F, "field 'm' = 0" }, wg.rbf.from_table, with("m", 0))
    refuses({ F, "field 'l' must be an integer, got a non-integer number" }, wg.rbf.from_table, with("l", 1.5))
    refuses({ F, "m = 10 centres but nsamples = 9" }, wg.rbf.from_table, with("nsamples", 9))
    refuses({ F, "rank = 11 exceeds the 10 unknowns" }, wg.rbf.from_table, with("rank", 11))
    refuses({ F, "field 'method' must be" }, wg.rbf.from_table, with("method", "rbf"))
    refuses({ F, "field 'bias' must be a boolean" }, wg.rbf.from_table, with("bias", "yes"))
    refuses({ F, "field 'sigma' = 0; it must be finite and > 0" }, wg.rbf.from_table, with("sigma", 0))
    refuses({ F, "field 'lambda'" }, wg.rbf.from_table, with("lambda", -1))
    refuses({ F, "field 'train_rms'" }, wg.rbf.from_table, with("train_rms", 0 / 0))
    -- sizes: one number short, or the wrong s for the arrays
    local t = net:to_table()
    t.weights[#t.weights] = nil
    refuses({ F, "field 'weights' has 19 numbers, expected m x l = 20" }, wg.rbf.from_table, t)
    refuses({ F, "field 'centres' has 20 numbers, expected s x m = 30" }, wg.rbf.from_table, with("s", 3))
    refuses({ F, "field 'xmu' has 0 numbers, expected s = 2" }, wg.rbf.from_table, with("xmu", {}))
    -- values
    t = net:to_table()
    t.centres[3] = 0 / 0
    refuses({ F, "field 'centres'[3] is" }, wg.rbf.from_table, t)
    t = net:to_table()
    t.weights[2] = math.huge
    refuses({ F, "field 'weights'[2] is inf" }, wg.rbf.from_table, t)
    t = net:to_table()
    t.xsc[2] = 0
    refuses({ F, "field 'xsc'[2] = 0; it must be > 0" }, wg.rbf.from_table, t)
    t = net:to_table()
    t.ymu[1] = "0"
    refuses({ F, "field 'ymu'[1] must be a number, got string" }, wg.rbf.from_table, t)
    -- a regularization network has one centre per sample
    local all = wg.rbf.train(X, Y):to_table()
    all.nsamples = 61
    refuses({ F, "m = 60 but method \"all\" has one centre per sample (nsamples = 61)" }, wg.rbf.from_table, all)
    refuses({ "wagner.rbf.from_table: bad argument #1: table expected, got number" }, wg.rbf.from_table, 3)
  end)

  it("load names the file and what is wrong with it", function()
    local path = os.tmpname()
    local function write(s)
      local f = assert(io.open(path, "w"))
      f:write(s)
      f:close()
    end
    write("{ not json")
    refuses({ "wagner.rbf.load: '" .. path .. "' is not JSON" }, wg.rbf.load, path)
    write('{"format": "wagner-branch"}')
    refuses({ "wagner.rbf.load: '" .. path .. "' is not a saved wagner RBF network (format = wagner-branch)" },
      wg.rbf.load, path)
    local t = wg.rbf.train(X, Y):to_table()
    t.version = 7
    write(wg.json.encode(t))
    refuses({ "wagner.rbf.load: '" .. path .. "': RBF table: version 7 is newer" }, wg.rbf.load, path)
    os.remove(path)
    refuses({ "wagner.rbf.load: cannot open '" .. path .. "'" }, wg.rbf.load, path)
    refuses({ "wagner.rbf.load: bad argument #1: file name (a string) expected, got nil" }, wg.rbf.load)
    local net = wg.rbf.train(X, Y)
    refuses({ "RBF:save: bad argument #1: file name (a string) expected, got number" }, net.save, net, 3)
    refuses({ "RBF:save: bad argument #2: metadata table expected, got string" }, net.save, net, path, "x")
    refuses({ "RBF:save: cannot encode the metadata", "metadata.bad" }, net.save, net, path, { bad = 0 / 0 })
    refuses({ "RBF:save: cannot open '/nonexistent-dir/x.json'" }, net.save, net, "/nonexistent-dir/x.json")
    os.remove(path)
  end)
end)

describe("RBF argument checking", function()
  local X, Y = data2(20, 31)
  local T = "wagner.rbf.train: "
  it("train names the argument and the numbers", function()
    refuses({ T, "bad argument #1: X must be a wagner.Matrix or a list of rows, got string" }, wg.rbf.train, "X", Y)
    refuses({ T, "bad argument #2: Y must be a wagner.Matrix or a list of rows, got nil" }, wg.rbf.train, X)
    refuses({ T, "bad argument #2: Y has 10 rows, X has 20" }, wg.rbf.train, X, wg.mat.zeros(10, 1))
    local Xn = X:copy()
    Xn:set(3, 2, 0 / 0)
    refuses({ T, "bad argument #1: matrix (20x2) has a NaN or Inf at (3,2)" }, wg.rbf.train, Xn, Y)
    refuses({ T, "bad argument #1: X must be a real matrix" }, wg.rbf.train, wg.mat.zeros(20, 2) * wg.i, Y)
    refuses({ T, "bad argument #1: X[2] has 1 entries but X[1] has 2" }, wg.rbf.train, { { 1, 2 }, { 3 } }, { 1, 2 })
    refuses({ T, "bad argument #1: X[2][2] must be a number, got string" }, wg.rbf.train, { { 1, 2 }, { 3, "4" } }, { 1, 2 })
    refuses({ T, "bad argument #1: X has no rows" }, wg.rbf.train, {}, {})
    refuses({ T, "bad argument #3: options table expected, got number" }, wg.rbf.train, X, Y, 5)
    refuses({ T, "unknown option 'center' (allowed: method, centres," }, wg.rbf.train, X, Y, { center = 3 })
    refuses({ T, "option 'method' must be \"all\", \"random\", \"kmeans\" or \"ols\", got gauss" },
      wg.rbf.train, X, Y, { method = "gauss" })
    refuses({ T, "method \"ols\" needs option 'centres' (the number of centres, 1..20)" }, wg.rbf.train, X, Y, { method = "ols" })
    refuses({ T, "option 'centres' = 21; it must be in [1, 20]" }, wg.rbf.train, X, Y, { method = "kmeans", centres = 21 })
    refuses({ T, "option 'centres' = 0" }, wg.rbf.train, X, Y, { method = "random", centres = 0 })
    refuses({ T, "option 'centres' = 5 needs method = \"random\", \"kmeans\" or \"ols\"" }, wg.rbf.train, X, Y, { centres = 5 })
    refuses({ T, "option 'centres' must be an integer" }, wg.rbf.train, X, Y, { method = "ols", centres = 2.5 })
    refuses({ T, "option 'sigma' = -1" }, wg.rbf.train, X, Y, { sigma = -1 })
    refuses({ T, "option 'sigma_scale' = 0" }, wg.rbf.train, X, Y, { sigma_scale = 0 })
    refuses({ T, "option 'lambda' = -0.5; it must be finite and >= 0" }, wg.rbf.train, X, Y, { lambda = -0.5 })
    refuses({ T, "option 'rcond' = 2" }, wg.rbf.train, X, Y, { rcond = 2 })
    refuses({ T, "option 'bias' must be a boolean, got number" }, wg.rbf.train, X, Y, { bias = 1 })
    refuses({ T, "option 'seed' = -3" }, wg.rbf.train, X, Y, { method = "random", centres = 3, seed = -3 })
    refuses({ T, "option 'max_iter' = 0" }, wg.rbf.train, X, Y, { max_iter = 0 })
    refuses({ T, "expected at most 3 arguments, got 4" }, wg.rbf.train, X, Y, {}, 1)
    -- one sample: d_max = 0, the default spread is refused by the core, with fn's name
    refuses({ T, "one sample gives d_max = 0" }, wg.rbf.train, { 1 }, { 2 })
  end)

  it("the methods name themselves and their argument", function()
    local net = wg.rbf.train(X, Y, { method = "ols", centres = 5 })
    refuses({ "RBF:eval: bad argument #1: x has 3 components, the network has 2 inputs" }, net.eval, net, { 1, 2, 3 })
    refuses({ "RBF:eval: bad argument #1: x[2] is" }, net.eval, net, { 1, 0 / 0 })
    refuses({ "RBF:eval: bad argument #1: x[1] must be a number, got string" }, net.eval, net, { "a", 1 })
    refuses({ "RBF:eval: bad argument #1: x is a number but the network has 2 inputs" }, net.eval, net, 1)
    refuses({ "RBF:eval: bad argument #1: x must be a real vector, got a 2x2 real matrix" }, net.eval, net, wg.mat.zeros(2, 2))
    refuses({ "RBF:eval: bad argument #1: x must be a list of 2 numbers or a vector, got nil" }, net.eval, net)
    refuses({ "RBF:eval: bad self: wagner.RBF expected, got wagner.Matrix" }, net.eval, X, { 1, 2 })
    refuses({ "RBF:eval_many: bad argument #1: X has 3 columns, the network has 2 inputs" }, net.eval_many, net, wg.mat.zeros(4, 3))
    local Z = wg.mat.zeros(4, 2)
    Z:set(2, 1, 0 / 0)
    refuses({ "RBF:eval_many: bad argument #1: matrix (4x2) has a NaN or Inf at (2,1)" }, net.eval_many, net, Z)
    refuses({ "RBF:centre: bad argument #1: centre index 6 out of range [1, 5]" }, net.centre, net, 6)
    refuses({ "RBF:train_error: bad argument #1: k = 0 out of range [1, 5]" }, net.train_error, net, 0)
    refuses({ "RBF:train_error: bad argument #1: k (a centre count) must be an integer, got no value" }, net.train_error, net)
    refuses({ "RBF:info: expected at most 0 arguments, got 1" }, net.info, net, 1)
  end)

  it("centre_sweep names its options", function()
    local S = "wagner.rbf.centre_sweep: "
    refuses({ S, "bad argument #3: options table {counts = {...}, ...} expected, got nil" }, wg.rbf.centre_sweep, X, Y)
    refuses({ S, "option 'counts' (a list of centre counts) is needed, got nil" }, wg.rbf.centre_sweep, X, Y, {})
    refuses({ S, "counts[2] = 30; it must be in [1, 20]" }, wg.rbf.centre_sweep, X, Y, { counts = { 5, 30 } })
    refuses({ S, "counts[1] must be an integer" }, wg.rbf.centre_sweep, X, Y, { counts = { "5" } })
    refuses({ S, "option 'counts' is empty" }, wg.rbf.centre_sweep, X, Y, { counts = {} })
    refuses({ S, "method \"all\" has one centre per sample" }, wg.rbf.centre_sweep, X, Y, { counts = { 5 }, method = "all" })
    refuses({ S, "give both 'Xval' and 'Yval', or neither" }, wg.rbf.centre_sweep, X, Y, { counts = { 5 }, Xval = X })
    refuses({ S, "option 'Xval' has 1 columns, X has 2" }, wg.rbf.centre_sweep, X, Y,
      { counts = { 5 }, Xval = wg.mat.zeros(3, 1), Yval = wg.mat.zeros(3, 1) })
    refuses({ S, "option 'Yval' has 2 rows, 'Xval' has 3" }, wg.rbf.centre_sweep, X, Y,
      { counts = { 5 }, Xval = wg.mat.zeros(3, 2), Yval = wg.mat.zeros(2, 1) })
    refuses({ S, "give 'sigma_scales' or one of 'sigma_scale', 'sigma', not both" }, wg.rbf.centre_sweep, X, Y,
      { counts = { 5 }, sigma_scales = { 1 }, sigma_scale = 2 })
    refuses({ S, "sigma_scales[2] = -1" }, wg.rbf.centre_sweep, X, Y, { counts = { 5 }, sigma_scales = { 1, -1 } })
    local Xn = wg.mat.zeros(3, 2)
    Xn:set(1, 2, 0 / 0)
    refuses({ S, "option 'Xval': matrix (3x2) has a NaN or Inf at (1,2)" }, wg.rbf.centre_sweep, X, Y,
      { counts = { 5 }, Xval = Xn, Yval = wg.mat.zeros(3, 1) })
    refuses({ S, "option 'Yval': Yval must be a wagner.Matrix or a list of rows, got string" },
      wg.rbf.centre_sweep, X, Y, { counts = { 5 }, Xval = wg.mat.zeros(3, 2), Yval = "y" })
    refuses({ S, "unknown option 'count'" }, wg.rbf.centre_sweep, X, Y, { count = { 5 } })
    refuses({ S, "bad argument #2: Y has 3 rows, X has 20" }, wg.rbf.centre_sweep, X, wg.mat.zeros(3, 1), { counts = { 2 } })
  end)

  it("refuses a closed network in every method; close is idempotent", function()
    local net = wg.rbf.train(X, Y, { method = "kmeans", centres = 4 })
    net:close()
    net:close()
    assert.equal("wagner.RBF (closed)", tostring(net))
    local calls = {
      eval = { { 1, 2 } }, eval_many = { X }, info = {}, train_error = { 1 }, error_curve = {},
      centre = { 1 }, centres = {}, weights = {}, to_table = {},
    }
    for name, args in pairs(calls) do
      refuses({ "RBF:" .. name .. ": bad self: attempt to use a closed wagner.RBF" }, net[name], net, table.unpack(args))
    end
    local path = os.tmpname()
    refuses({ "RBF:save: bad self: attempt to use a closed wagner.RBF" }, net.save, net, path)
    os.remove(path)
    do
      local n2 <close> = wg.rbf.train(X, Y)
      net = n2
    end
    refuses({ "attempt to use a closed wagner.RBF" }, net.eval, net, { 1, 2 })
  end)
end)

describe("RBF and NARX names (issue 12)", function()
  it("max_iter is the k-means limit; kmeans_maxit still works, as max_iter", function()
    local X, Y = {}, {}
    for i = 1, 80 do
      local x = { math.sin(i), math.cos(3 * i) }
      X[i], Y[i] = x, { x[1] * x[2] }
    end
    -- one iteration of Lloyd's method against many: the limit is read, under either name
    local a = wg.rbf.train(X, Y, { method = "kmeans", centres = 10, seed = 3, max_iter = 1 })
    local b = wg.rbf.train(X, Y, { method = "kmeans", centres = 10, seed = 3, kmeans_maxit = 1 })
    local c = wg.rbf.train(X, Y, { method = "kmeans", centres = 10, seed = 3, max_iter = 100 })
    assert.equal(1, a:info().iterations)
    assert.equal(a:info().train_rms, b:info().train_rms)
    assert.is_true(c:info().iterations > 1)
    assert.equal(c:info().iterations, c:info().kmeans_iters) -- the old field name, deprecated
    assert.error_matches(function() wg.rbf.train(X, Y, { method = "kmeans", centres = 10, max_iter = 1, kmeans_maxit = 1 }) end,
      "kmeans_maxit")
  end)

  it("ROM rows and records carry p with vstar as its alias", function()
    local rom = wg.rom
    local sec = rom.section { mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_ratio = 0.2 }
    local L = rom.wagner_loads { a = -0.5, ds = 1 }
    local rows = rom.sweep { section = sec, loads = L, vstars = { 7 }, steps = 300, alpha0 = 0.01, progress = false }
    assert.equal(7, rows[1].p)
    assert.equal(7, rows[1].vstar)
    local recs = rom.self_excited { section = sec, loads = L, sub = { p = 5, alpha0 = 0.02, steps = 50 } }
    assert.equal(5, recs[1].source.p)
    assert.equal(5, recs[1].source.vstar)
    local a = sec:simulate { p = 6, loads = L, steps = 20, alpha0 = 0.01, progress = false }
    local b = sec:simulate { vstar = 6, loads = L, steps = 20, alpha0 = 0.01, progress = false }
    assert.equal(0, (a:states() - b:states()):abs():max())
  end)

  it("narx_from_table still rebuilds a network (deprecated for from_table)", function()
    local U, Y = wg.mat.zeros(40, 1), wg.mat.zeros(40, 1)
    for k = 1, 40 do
      U:set(k, 1, math.sin(0.3 * k))
      Y:set(k, 1, 0.5 * U(k, 1) + (k > 1 and 0.2 * Y(k - 1, 1) or 0))
    end
    local net = wg.rom.narx_train({ { u = U, y = Y } }, { m = 1, n = 1, ds = 1, method = "ols", centres = 5 })
    local t = net:to_table()
    local a = wg.rom.narx_from_table(t.network, t.narx)
    local b = wg.rom.from_table(t)
    assert.equal(0, (a:predict(U, Y) - b:predict(U, Y)):abs():max())
  end)
end)
