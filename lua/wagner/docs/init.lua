--- wagner.docs: the API reference as data.
-- Every Lua-visible function and type of the engine has an entry here; help() prints them, and
-- docs/api.md is generated from them (`wagner -e 'io.write(require("wagner.docs").markdown())'`).
-- tests/lua/docs_spec.lua checks both directions: every exported function has an entry, every
-- entry names something that exists, and docs/api.md is up to date.
local docs = {}

-- Reference areas, in the order they appear in docs/api.md. Each is lua/wagner/docs/<name>.lua,
-- returning a list of { name =, sig =, summary =, text = } entries.
docs.areas = {
  { module = "matrix", title = "Matrices and complex scalars" },
  { module = "linalg", title = "Linear algebra" },
  { module = "model", title = "Models" },
  { module = "section", title = "Typical sections and aerodynamic functions" },
  { module = "bact_nata", title = "BACT, NATA and static aeroelasticity" },
  { module = "modal", title = "Modal models and Nastran import" },
  { module = "flutter", title = "Flutter solvers and the standard atmosphere" },
  { module = "rfa", title = "Rational function approximation" },
  { module = "nonlinear", title = "Nonlinear elements and systems" },
  { module = "ode", title = "Time integration, LCO extraction and sweeps" },
  { module = "cont", title = "Numerical continuation" },
  { module = "nform", title = "Hopf normal forms" },
  { module = "rom", title = "Reduced-order models: RBF networks and NARX ROMs" },
  { module = "aero", title = "Dynamic stall (Leishman-Beddoes)" },
  { module = "plot", title = "Plots (gnuplot)" },
  { module = "testing", title = "Regression suites (wagner test)" },
  { module = "repl", title = "The REPL helpers" },
}

-- Modules that are not fields of the wagner table but are part of the API.
docs.extra_modules = { "wagner.repl", "wagner.cli" }

local entries, by_name

local function load_entries()
  if entries then return entries, by_name end
  entries, by_name = {}, {}
  for _, area in ipairs(docs.areas) do
    local ok, list = pcall(require, "wagner.docs." .. area.module)
    if not ok then
      if not tostring(list):find("module 'wagner.docs." .. area.module .. "' not found", 1, true) then
        error(list, 0)
      end
      list = {}
    end
    for _, e in ipairs(list) do
      assert(type(e.name) == "string" and e.name ~= "", "doc entry without a name in area " .. area.module)
      if by_name[e.name] then error("wagner.docs: duplicate entry " .. e.name, 0) end
      e.area = area.module
      e.sig = e.sig or e.name
      e.summary = e.summary or ""
      e.text = e.text or ""
      entries[#entries + 1] = e
      by_name[e.name] = e
    end
  end
  return entries, by_name
end

--- docs.entries() -> list of all entries; docs.get(name) -> entry or nil.
function docs.entries() return (load_entries()) end
function docs.get(name)
  local _, map = load_entries()
  return map[name]
end

local skip_meta = { __index = true, __name = true, __gc = true, __close = true, __metatable = true,
                    __newindex = true, __mode = true }

--- docs.exported(wagner) -> list of { name =, value = } for every function (and constant) the
-- engine exports: fields of wagner and its module tables, methods and metamethods of each
-- registered type (metatables named "wagner.<Type>" in the registry).
function docs.exported(wagner)
  wagner = wagner or require "wagner"
  local out, seen_tables = {}, {}
  local types = {}
  for k, mt in pairs(debug.getregistry()) do
    if type(k) == "string" and k:match("^wagner%.%u") and type(mt) == "table" then
      types[k:sub(8)] = mt
    end
  end
  local function walk(t, prefix)
    if seen_tables[t] then return end
    seen_tables[t] = true
    for k, v in pairs(t) do
      if type(k) == "string" then
        local name = prefix .. "." .. k
        if type(v) == "table" then
          -- a type's methods table (wagner.Matrix) is listed below as Type:method
          if not types[k] then walk(v, name) end
        elseif type(v) == "function" or prefix == "wagner" then
          -- functions everywhere; other values (wagner.version, wagner.i) at the top level only,
          -- since the tables of option defaults deeper down are documented with their function
          out[#out + 1] = { name = name, value = v }
        end
      end
    end
  end
  walk(wagner, "wagner")
  for _, modname in ipairs(docs.extra_modules) do
    local ok, mod = pcall(require, modname)
    if ok and type(mod) == "table" then walk(mod, modname) end
  end
  for tname, mt in pairs(types) do
    local methods = wagner[tname]
    if type(methods) ~= "table" and type(mt.__index) == "table" then methods = mt.__index end
    if type(methods) == "table" then
      for k, v in pairs(methods) do
        if type(k) == "string" and type(v) == "function" then
          out[#out + 1] = { name = tname .. ":" .. k, value = v }
        end
      end
    end
    for k, v in pairs(mt) do
      if type(k) == "string" and k:match("^__") and not skip_meta[k] and type(v) == "function" then
        out[#out + 1] = { name = tname .. ":" .. k, value = v }
      end
    end
  end
  table.sort(out, function(a, b) return a.name < b.name end)
  return out
end

--- docs.markdown() -> the text of docs/api.md.
function docs.markdown()
  load_entries()
  local lines = {
    "# Wagner Lua API reference",
    "",
    "Generated from `lua/wagner/docs/*.lua` by",
    "`wagner -e 'io.write(require(\"wagner.docs\").markdown())' > docs/api.md`;",
    "`tests/lua/docs_spec.lua` fails when this file is stale or when an exported function has no",
    "entry. In the REPL, `help(x)` prints the same text.",
    "",
    "Conventions: indices are 1-based; `A`, `B` are `wagner.Matrix` values, `z` a `wagner.Complex`;",
    "errors are Lua errors whose message starts with the function's name",
    "(`Matrix:solve: bad argument #1: ...`).",
    "",
  }
  for _, area in ipairs(docs.areas) do
    local any = false
    for _, e in ipairs(entries) do
      if e.area == area.module then
        if not any then
          lines[#lines + 1] = "## " .. area.title
          lines[#lines + 1] = ""
          any = true
        end
        lines[#lines + 1] = "### `" .. e.name .. "`"
        lines[#lines + 1] = ""
        lines[#lines + 1] = "`" .. e.sig .. "`"
        lines[#lines + 1] = ""
        if e.summary ~= "" then lines[#lines + 1] = e.summary; lines[#lines + 1] = "" end
        if e.text ~= "" then lines[#lines + 1] = e.text; lines[#lines + 1] = "" end
      end
    end
  end
  return table.concat(lines, "\n")
end

return docs
