-- Ctrl-C in a ROM sweep run by the wagner executable: the sweep stops with an error that names
-- where it stopped, and wagner.rom.interrupted() keeps the rows already finished (no lost work).
local exe = os.getenv("WG_EXE") or ((os.getenv("WG_SOURCE_DIR") or ".") .. "/build/wagner")

local function q(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

describe("wagner.rom.sweep under SIGINT", function()
  it("stops, says where, and keeps the finished rows", function()
    local ready, out, lua = os.tmpname(), os.tmpname(), os.tmpname()
    os.remove(ready)
    local f = assert(io.open(lua, "w"))
    f:write(string.format([[
local wg = require "wagner"
local sec = wg.rom.section { mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_ratio = 0.2 }
-- the same section whose second run sends SIGINT to this process as it starts: the signal lands
-- inside that run's C coupling (polled every 256 steps) after the first point has finished, at
-- the same place whatever the machine's speed
local real = sec.simulate
local runs = 0
sec.simulate = function(self, o)
  runs = runs + 1
  if runs == 2 then io.popen("kill -INT $PPID"):close() end -- (system() would ignore the signal)
  return real(self, o)
end
local L = wg.rom.wagner_loads { a = -0.5, ds = 0.01 }
local v = {}
for i = 1, 400 do v[i] = 4 + 0.001 * i end
local ok, err = pcall(wg.rom.sweep, { section = sec, loads = L, vstars = v, steps = 200000, alpha0 = 0.01,
  progress = false })
io.write(tostring(ok), "\n", tostring(err), "\n", #(wg.rom.interrupted() or {}), "\n")
]]))
    f:close()
    local sh = string.format([[
%s %s > %s 2>&1 &
pid=$!
( sleep 120; kill -9 $pid ) > /dev/null 2>&1 &
watchdog=$!
wait $pid
status=$?
kill $watchdog 2> /dev/null
exit $status
]], q(exe), q(lua), q(out))
    local shf = os.tmpname()
    local g = assert(io.open(shf, "w"))
    g:write(sh)
    g:close()
    os.execute("sh " .. q(shf))
    local r = assert(io.open(out)):read("a")
    os.remove(out); os.remove(lua); os.remove(shf)
    local okline, errline, nrows = r:match("^(%S+)\n(.-)\n(%d+)\n")
    assert.equal("false", okline, r)
    assert.truthy(errline:find("wagner.rom.sweep: interrupted at V* =", 1, true), r)
    -- the point finished before the signal is kept
    assert.equal(1, tonumber(nrows), r)
    assert.truthy(errline:find("(point 2 of 400)", 1, true), r)
    assert.truthy(errline:find("the " .. nrows .. " finished rows are in wagner.rom.interrupted()", 1, true), r)
  end)
end)
