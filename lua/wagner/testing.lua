--- wagner.testing: regression suites for a user's own models (`wagner test`).
--
-- A suite is a folder of Lua scripts (every *.lua file below it, baselines/ excluded) or a
-- list of files. Each script runs in its own wagner process, computes its analysis and records
-- named quantities:
--
--   local t = wagner.testing
--   t.near("flutter_speed", r.flutter[1].V, { rel = 1e-4 })      -- against the baseline
--   t.near("U_L", hopf.p, { expect = 6.2851, abs = 1e-4 })        -- against a known value
--   t.equal("folds", #folds)                                       -- exact (integers, strings)
--   t.truthy("converged", branch:info().status == "ok")
--
-- The first run (or `--update`) writes each script's baseline, baselines/<script>.json next to
-- the script, with the values and tolerances; later runs compare every quantity with it and
-- report each difference with the expected value, the value got and the tolerance. A quantity
-- checked against `expect` is compared with that value and not with a baseline. Exit status 0
-- when every check passed, 1 otherwise; `--junit FILE` writes a JUnit XML report; `--jobs N`
-- runs N scripts at once.
local json = require "wagner.json"
local files = require "wagner.files"

local M = {}

local FORMAT, VERSION = "wagner-baseline", 1

-- {=== the checks (in the child process that runs one script)

local records, order = nil, nil

local function record(fn, name, entry)
  if records == nil then
    error(fn .. ": checks are recorded only in a script run by `wagner test`", 3)
  end
  if type(name) ~= "string" or name == "" then
    error(string.format("%s: bad argument #1 (a check name expected, got %s)", fn, type(name)), 3)
  end
  if records[name] then
    error(string.format("%s: the check name '%s' is used twice in this script", fn, name), 3)
  end
  records[name] = entry
  order[#order + 1] = name
end

local function tolerances(fn, opts)
  opts = opts or {}
  if type(opts) ~= "table" then error(fn .. ": bad argument #3 (options table expected)", 3) end
  for k in pairs(opts) do
    if k ~= "rel" and k ~= "abs" and k ~= "expect" then
      error(string.format("%s: unknown option '%s' (allowed: abs, expect, rel)", fn, tostring(k)), 3)
    end
  end
  for _, k in ipairs { "rel", "abs" } do
    local v = opts[k]
    if v ~= nil and (type(v) ~= "number" or not (v >= 0) or v == math.huge) then
      error(string.format("%s: option '%s' must be a finite number >= 0, got %s", fn, k, tostring(v)), 3)
    end
  end
  if opts.rel == nil and opts.abs == nil then
    error(fn .. ": give a tolerance: rel = (relative) and/or abs = (absolute)", 3)
  end
  return opts
end

--- testing.near(name, value, {rel =, abs =, expect =}): a number that must stay within
-- max(abs, rel |expected|) of its baseline (or of expect).
function M.near(name, value, opts)
  local fn = "wagner.testing.near"
  opts = tolerances(fn, opts)
  if type(value) ~= "number" or value ~= value then
    error(string.format("%s: '%s' must be a number, got %s", fn, tostring(name), tostring(value)), 2)
  end
  if opts.expect ~= nil and type(opts.expect) ~= "number" then
    error(string.format("%s: option 'expect' must be a number, got %s", fn, type(opts.expect)), 2)
  end
  record(fn, name, { kind = "near", value = value, rel = opts.rel or 0, abs = opts.abs or 0, expect = opts.expect })
end

--- testing.equal(name, value): an integer, a string or a boolean that must equal its baseline.
function M.equal(name, value)
  local fn = "wagner.testing.equal"
  local t = type(value)
  if not (t == "string" or t == "boolean" or math.type(value) == "integer") then
    error(string.format("%s: '%s' must be an integer, a string or a boolean, got %s (use near for floats)",
      fn, tostring(name), math.type(value) or t), 2)
  end
  record(fn, name, { kind = "equal", value = value })
end

--- testing.truthy(name, cond): a condition that must hold (no baseline needed).
function M.truthy(name, cond)
  record("wagner.testing.truthy", name, { kind = "truthy", value = cond and true or false })
end

-- }===

-- {=== comparing with a baseline

local function within(got, want, rel, abs)
  return math.abs(got - want) <= math.max(abs, rel * math.abs(want))
end

local function fmt(v)
  if math.type(v) == "float" then return string.format("%.10g", v) end
  return tostring(v)
end

-- the outcome of one check: {name, ok, message}
local function judge(name, r, base)
  if r.kind == "truthy" then
    return { name = name, ok = r.value, message = r.value and "" or "the condition is false" }
  end
  if r.kind == "near" and r.expect ~= nil then
    local ok = within(r.value, r.expect, r.rel, r.abs)
    return { name = name, ok = ok, message = ok and "" or string.format("expected %s, got %s (tolerance rel %g, abs %g)",
      fmt(r.expect), fmt(r.value), r.rel, r.abs) }
  end
  local b = base and base[name]
  if b == nil then return { name = name, ok = true, new = true, message = "new: recorded in the baseline" } end
  if r.kind == "near" then
    local ok = type(b.value) == "number" and within(r.value, b.value, r.rel, r.abs)
    return { name = name, ok = ok, message = ok and "" or string.format("expected %s, got %s (tolerance rel %g, abs %g)",
      fmt(b.value), fmt(r.value), r.rel, r.abs) }
  end
  local ok = b.value == r.value
  return { name = name, ok = ok, message = ok and "" or string.format("expected %s, got %s", fmt(b.value), fmt(r.value)) }
end

local function baseline_path(script)
  local dir, base = script:match("^(.*)/([^/]+)%.lua$")
  if not dir then dir, base = ".", script:gsub("%.lua$", "") end
  return dir .. "/baselines/" .. base .. ".json"
end

local function read_baseline(path, script)
  local f = io.open(path, "rb")
  if not f then return nil end
  local text = f:read("a")
  f:close()
  local ok, t = pcall(json.decode, text)
  if not ok or type(t) ~= "table" then
    error(string.format("wagner test: the baseline '%s' of %s is not valid JSON; fix it, or rewrite it with --update", path, script), 0)
  end
  if t.format ~= FORMAT then
    error(string.format("wagner test: '%s' is not a wagner baseline (format %s)", path, tostring(t.format)), 0)
  end
  if t.version ~= VERSION then
    error(string.format("wagner test: the baseline '%s' is version %s of the format; this wagner reads version %d (rewrite it with --update)",
      path, tostring(t.version), VERSION), 0)
  end
  if type(t.checks) ~= "table" then error(string.format("wagner test: the baseline '%s' has no checks table", path), 0) end
  return t.checks
end

-- }===

-- {=== running

local function shq(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end

-- the wagner executable that runs the scripts: this process's own (or $WG_EXE)
local function exe()
  local e = os.getenv("WG_EXE")
  if e and e ~= "" then return e end
  local h = io.popen("readlink /proc/$PPID/exe 2>/dev/null") -- the shell's parent: this process
  local self = h and h:read("l")
  if h then h:close() end
  return (self and self ~= "") and self or "wagner"
end

--- testing._child(script, result): runs one script, recording its checks into the JSON file
-- result (internal: what `wagner test` runs in each child process).
function M._child(script, result)
  records, order = {}, {}
  local ok, err = xpcall(dofile, function(e)
    -- the script's own frames: the traceback up to the runner's dofile
    return (debug.traceback(e, 2):gsub("\n%s*%[C%]: in function 'dofile'.*$", ""))
  end, script)
  local out = { ok = ok, error = not ok and tostring(err) or nil, checks = {}, order = order }
  for name, r in pairs(records) do out.checks[name] = r end
  files.write(result, json.encode(out), "wagner test")
end

local function start(script)
  local result = os.tmpname()
  local cmd = string.format("%s -e %s 2>&1", shq(exe()),
    shq(string.format("require('wagner.testing')._child(%q, %q)", script, result)))
  return { script = script, result = result, pipe = assert(io.popen(cmd, "r")) }
end

local function finish(job)
  local output = job.pipe:read("a")
  job.pipe:close()
  local f = io.open(job.result, "rb")
  local text = f and f:read("a") or ""
  if f then f:close() end
  os.remove(job.result)
  local ok, res = pcall(json.decode, text)
  if not ok or type(res) ~= "table" then
    res = { ok = false, error = "the script's process ended without a result:\n" .. output, checks = {}, order = {} }
  end
  res.output = output
  return res
end

local function find_scripts(paths)
  local list = {}
  for _, p in ipairs(paths) do
    if p:match("%.lua$") then
      list[#list + 1] = p
    else
      local h = io.popen("find " .. shq(p) .. " -name '*.lua' -not -path '*/baselines/*' -type f | sort")
      for line in h:lines() do list[#list + 1] = line end
      h:close()
    end
  end
  return list
end

local function xml(s)
  return (tostring(s):gsub("[&<>\"]", { ["&"] = "&amp;", ["<"] = "&lt;", [">"] = "&gt;", ['"'] = "&quot;" }))
end

local function junit(path, results)
  local out = { '<?xml version="1.0" encoding="UTF-8"?>', "<testsuites>" }
  for _, r in ipairs(results) do
    local fails = 0
    for _, c in ipairs(r.outcomes) do if not c.ok then fails = fails + 1 end end
    out[#out + 1] = string.format('  <testsuite name="%s" tests="%d" failures="%d" errors="%d">', xml(r.script),
      #r.outcomes, fails, r.error and 1 or 0)
    for _, c in ipairs(r.outcomes) do
      out[#out + 1] = string.format('    <testcase classname="%s" name="%s">', xml(r.script), xml(c.name))
      if not c.ok then out[#out + 1] = string.format('      <failure message="%s"/>', xml(c.message)) end
      out[#out + 1] = "    </testcase>"
    end
    if r.error then
      out[#out + 1] = string.format('    <testcase classname="%s" name="(script)"><error message="%s"/></testcase>',
        xml(r.script), xml(r.error))
    end
    out[#out + 1] = "  </testsuite>"
  end
  out[#out + 1] = "</testsuites>"
  files.write(path, table.concat(out, "\n") .. "\n", "wagner test")
end

local usage = [[usage: wagner test [--update] [--junit FILE] [--jobs N] [DIR|FILE ...]
  runs every *.lua script below each DIR (default: the current folder) and each FILE, each in
  its own process, comparing the quantities it checks (wagner.testing.near/equal/truthy) with
  its baseline, baselines/<script>.json beside it (written on the first run)
  --update      rewrite the baselines from this run
  --junit FILE  a JUnit XML report
  --jobs N      run N scripts at once (default 1)]]

local function main(argv)
  local update, junit_path, jobs, paths = false, nil, 1, {}
  local i = 1
  while i <= #argv do
    local a = argv[i]
    if a == "--update" then update = true
    elseif a == "--junit" then i = i + 1; junit_path = argv[i]
      if not junit_path then error("wagner test: --junit needs a file name", 0) end
    elseif a == "--jobs" then i = i + 1; jobs = math.tointeger(tonumber(argv[i] or ""))
      if not jobs or jobs < 1 then error("wagner test: --jobs needs a whole number >= 1, got " .. tostring(argv[i]), 0) end
    elseif a == "--help" or a == "-h" then print(usage); return true
    elseif a:sub(1, 2) == "--" then error(string.format("wagner test: unknown option '%s'\n%s", a, usage), 0)
    else paths[#paths + 1] = a end
    i = i + 1
  end
  if #paths == 0 then paths[1] = "." end
  local scripts = find_scripts(paths)
  if #scripts == 0 then error("wagner test: no *.lua scripts in " .. table.concat(paths, ", "), 0) end
  -- baselines are read (and refused when corrupt) before anything runs
  local bases = {}
  for _, s in ipairs(scripts) do bases[s] = not update and read_baseline(baseline_path(s), s) or nil end

  local results, running, next_i = {}, {}, 1
  local function collect(job)
    local res = finish(job)
    res.script = job.script
    results[#results + 1] = res
  end
  while next_i <= #scripts or #running > 0 do
    while #running < jobs and next_i <= #scripts do
      running[#running + 1] = start(scripts[next_i])
      next_i = next_i + 1
    end
    collect(table.remove(running, 1))
  end
  table.sort(results, function(a, b) return a.script < b.script end)

  local passed, failed = 0, 0
  for _, r in ipairs(results) do
    local base = bases[r.script]
    r.outcomes = {}
    for _, name in ipairs(r.order or {}) do r.outcomes[#r.outcomes + 1] = judge(name, r.checks[name], base) end
    if base then -- a quantity of the baseline that the script no longer checks
      for name in pairs(base) do
        if not r.checks[name] then
          r.outcomes[#r.outcomes + 1] = { name = name, ok = false, message = "in the baseline but not checked by the script" }
        end
      end
    end
    local bad, new = {}, 0
    for _, c in ipairs(r.outcomes) do
      if c.ok then passed = passed + 1 else failed = failed + 1; bad[#bad + 1] = c end
      if c.new then new = new + 1 end
    end
    if r.error then failed = failed + 1 end
    print(string.format("%s %s: %d checks%s", (#bad == 0 and not r.error) and "ok  " or "FAIL", r.script, #r.outcomes,
      update and " (baseline rewritten)" or new > 0 and string.format(" (%d new)", new) or ""))
    for _, c in ipairs(bad) do print(string.format("     %s: %s", c.name, c.message)) end
    if r.error then print("     the script failed: " .. r.error:gsub("\n", "\n     ")) end
    -- baselines: written on --update, and for checks the baseline does not have yet (never
    -- overwriting a recorded value without --update)
    if not r.error and (update or new > 0 or not base) then
      local checks = {}
      for name, v in pairs(base or {}) do checks[name] = v end
      for name, c in pairs(r.checks) do
        if c.kind ~= "truthy" and c.expect == nil and (update or checks[name] == nil) then
          checks[name] = { kind = c.kind, value = c.value, rel = c.rel, abs = c.abs }
        end
      end
      local path = baseline_path(r.script)
      os.execute("mkdir -p " .. shq(path:match("^(.*)/[^/]+$")))
      files.write(path, json.encode({ format = FORMAT, version = VERSION, script = r.script:match("[^/]+$"), checks = checks },
        { indent = true }) .. "\n", "wagner test")
    end
  end
  if junit_path then junit(junit_path, results) end
  print(string.format("%d passed, %d failed", passed, failed))
  return failed == 0
end

--- testing.main(argv) -> true when every check passed (what `wagner test` runs). Its own
-- errors (bad options, a corrupt baseline) are printed without a traceback.
function M.main(argv)
  local ok, r = pcall(main, argv)
  if ok then return r end
  io.stderr:write(tostring(r), "\n")
  return false
end

-- }===

return M
