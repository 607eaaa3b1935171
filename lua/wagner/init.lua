--- wagner: nonlinear aeroelastic analysis.
-- The user-facing module table, built on the compiled core (wagner.core). Works the same from
-- the stock lua5.4 interpreter (`require "wagner"`) and inside the `wagner` executable.
local core = require "wagner.core"

local wagner = {}

wagner.version = core.version

--- Matrices: wagner.mat.* constructors and functions; wagner.mat{...} is wagner.mat.new{...}.
wagner.mat = core.mat
wagner.Matrix = core.Matrix      -- the methods of every matrix
wagner.Complex = core.Complex    -- the methods of every complex scalar

wagner.complex = core.complex
wagner.polar = core.polar
wagner.is_complex = core.is_complex
wagner.i = core.i

-- Shortcuts for the constructors used most (the same functions as wagner.mat.*).
wagner.zeros = core.mat.zeros
wagner.ones = core.mat.ones
wagner.eye = core.mat.eye
wagner.linspace = core.mat.linspace

--- Linear aeroelastic models (wagner.model.* constructors; methods in wagner.Model).
wagner.model = core.model
wagner.Model = core.Model
require "wagner.modal_io"        -- model.modal / from_csv / from_op4, io.op4.write (the layout policy)
wagner.io = core.io             -- matrix files: Nastran OUTPUT4, CSV (readers in l_modal.c)
wagner.static = require "wagner.static"   -- divergence, control reversal, static response
wagner.aero = core.aero          -- Theodorsen, T-functions, Wagner lags (l_section.c)

--- Flutter analyses (p, p-k, PKNL, k, Nastran-like decks) and the standard atmosphere.
do
  local f = require "wagner.flutter"
  wagner.flutter = f.flutter
  wagner.atmosphere = f.atmosphere
end

--- Rational function approximation of Q(ik) (wagner.rfa.fit; methods in wagner.RFA).
wagner.rfa = core.rfa
wagner.RFA = core.RFA

--- Nonlinear elements (wagner.nl.*), first-order systems, time integration and LCO analysis.
wagner.nl = {}                   -- element constructors (core.nl and the helpers below)
for k, v in pairs(core.nl) do wagner.nl[k] = v end

--- wagner.nl.nata_stall{params = , c_s = , name = }: the stall part of the NATA loads (Abdelkefi & Ghommem 2013
-- Eqs. 2-4), L = rho U^2 b s c_la (a_eff - c_s a_eff^3), M = rho U^2 b^2 s c_ma (a_eff - c_s
-- a_eff^3), a_eff = alpha + h'/U + (1/2 - a) b alpha'/U. The linear part is the NATA model's
-- own; the element adds the cubic one, as the generalized force (-L_nl, M_nl) on (h, alpha).
function wagner.nl.nata_stall(opts)
  local fn = "wagner.nl.nata_stall"
  if type(opts) ~= "table" then error(fn .. ": bad argument #1: options table expected", 2) end
  for k in pairs(opts) do
    if k ~= "params" and k ~= "c_s" and k ~= "name" then
      error(string.format("%s: unknown option '%s' (allowed: c_s, name, params)", fn, tostring(k)), 2)
    end
  end
  local p = opts.params
  if type(p) ~= "table" then error(fn .. ": field 'params' must be the NATA parameter table (models/nata.lua: params)", 2) end
  for _, k in ipairs { "b", "a", "c_l_alpha" } do
    if type(p[k]) ~= "number" then error(string.format("%s: params.%s must be a number", fn, k), 2) end
  end
  -- the derived fields (c_m_alpha) as wagner.model.nata derives them
  local ok, full = pcall(core.model.nata_params, p)
  if not ok then error((tostring(full):gsub("^wagner%.model%.nata_params", fn)), 2) end
  p = full
  if type(opts.c_s) ~= "number" then error(fn .. ": field 'c_s' (the stall coefficient) must be a number", 2) end
  local s = p.span or 1
  return core.nl.stall {
    a = { 0, 1 }, d = { 1, (0.5 - p.a) * p.b },
    w = { -p.b * s * p.c_l_alpha, p.b * p.b * s * p.c_m_alpha },
    c3 = opts.c_s, name = opts.name or "stall",
  }
end
wagner.Element = core.Element
wagner.system = core.system      -- wagner.system(model, opts) or wagner.system{nx =, f =}
wagner.System = core.System
require "wagner.trajectory"      -- Trajectory:save, wagner.ode.load (Lua, JSON)
wagner.ode = core.ode            -- solve, new (stepper), dde, methods
wagner.Ode = core.Ode
wagner.Trajectory = core.Trajectory
wagner.signal = core.signal      -- spectrum, lco on plain data
wagner.sim = require "wagner.sim" -- brute-force bifurcation diagrams
wagner.walltime = core.walltime  -- monotonic wall-clock seconds, for benchmarks

--- Continuation of equilibria, Hopf points and limit cycles (wagner.cont; branches are
-- wagner.Branch objects).
wagner.cont = require "wagner.cont"
wagner.nform = core.nform        -- Hopf normal forms: hopf(sys, hopf), amplitude(nf, p)
-- time-delay oscillator ROMs identified from a normal form (lua/wagner/delay_rom.lua): delay_rom,
-- delay_rom_normal_form, delay_rom_dde, delay_rom_simulate
for k, v in pairs(require "wagner.delay_rom") do wagner.nform[k] = v end
wagner.Branch = core.Branch
wagner.lb = core.lb              -- Leishman-Beddoes dynamic stall (l_lb.c): naca0012, static, forced, new
wagner.rom = require "wagner.rom"   -- recursive RBF (NARX) aerodynamic ROMs, coupling, sweeps
wagner.NARX = core.NARX
wagner.Loads = core.Loads
wagner.rbf, wagner.RBF = require "wagner.rbf", core.RBF -- Gaussian RBF networks (lua/wagner/rbf.lua)

--- Model:system(opts): the model's system x' = f(x; U, ...) with its elements (Model:add).
function core.Model.system(m, opts)
  return core.system(m, opts)
end

--- Safe loading of model data files (models/*.lua).
wagner.data = require "wagner.data"

--- help(x): prints the documentation of an engine function, type, module or name.
function wagner.help(x)
  return require("wagner.help").help(x)
end

--- JSON encoding and decoding (dkjson), for --json output of scripts.
wagner.json = require "wagner.json"
wagner.plot = require "wagner.plot" -- figures through gnuplot
wagner.testing = require "wagner.testing" -- checks for user regression suites (wagner test)

return wagner
