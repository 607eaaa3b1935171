--- wagner.cli: the small command-line conventions shared by the scripts under scripts/.
-- Every script prints a readable summary; with --json its last line of standard output is one
-- JSON object of its headline figures; --csv DIR writes its tables as CSV files into DIR.
local json = require "wagner.json"
local files = require "wagner.files"

local cli = {}

--- cli.parse(arg, usage [, flags]) -> {json = bool, csv = dir or nil, plot = file or nil,
-- rest = {...}, <flag> = bool}. flags lists a script's own boolean options ({quick = true}
-- accepts --quick). --plot FILE asks for the script's figure (wagner.plot; .png, .svg, .pdf).
-- Unknown options are an error that names them; --help prints usage and exits.
function cli.parse(argv, usage, flags)
  local o = { json = false, csv = nil, plot = nil, rest = {} }
  local i = 1
  argv = argv or {}
  while i <= #argv do
    local a = argv[i]
    if a == "--json" then
      o.json = true
    elseif a == "--csv" then
      i = i + 1
      o.csv = argv[i]
      if not o.csv then error("--csv needs a directory", 0) end
    elseif a == "--plot" then
      i = i + 1
      o.plot = argv[i]
      if not o.plot then error("--plot needs a file name (.png, .svg or .pdf)", 0) end
    elseif a == "--help" or a == "-h" then
      print(usage)
      os.exit(0)
    elseif flags and flags[a:sub(3)] and a:sub(1, 2) == "--" then
      o[a:sub(3)] = true
    elseif a:sub(1, 2) == "--" then
      error(string.format("unknown option '%s' (try --help)", a), 0)
    else
      o.rest[#o.rest + 1] = a
    end
    i = i + 1
  end
  return o
end

--- cli.values(argv, spec) -> values, rest: takes the value options (--name value) of spec out
-- of argv before cli.parse sees the boolean ones. spec maps a name to {default = , number =
-- true|nil}; a missing value or a non-number for a number option is an error naming it.
function cli.values(argv, spec)
  local vals, rest, i = {}, {}, 1
  argv = argv or {}
  for k, v in pairs(spec) do vals[k] = v.default end
  while i <= #argv do
    local name = argv[i]:match("^%-%-([%w_]+)$")
    local s = name and spec[name]
    if s then
      local v = argv[i + 1]
      if v == nil then error(string.format("--%s needs a value (try --help)", name), 0) end
      if s.number then
        local x = tonumber(v)
        if not x then error(string.format("--%s needs a number, got '%s'", name, v), 0) end
        v = x
      end
      vals[name] = v
      i = i + 2
    else
      rest[#rest + 1] = argv[i]
      i = i + 1
    end
  end
  return vals, rest
end

--- cli.csv_path(opts, name) -> the path of CSV file `name` in opts.csv, or nil.
function cli.csv_path(o, name)
  if not o.csv then return nil end
  os.execute(string.format("mkdir -p '%s'", o.csv:gsub("'", "'\\''")))
  return o.csv .. "/" .. name
end

--- cli.write_csv(opts, name, header, rows) -> the path written into opts.csv, or nil without
-- --csv. header lists the column names, rows are lists of values (floats with 17 digits).
function cli.write_csv(o, name, header, rows)
  local path = cli.csv_path(o, name)
  if not path then return nil end
  files.write(path, files.csv_text(header, rows), "wagner.cli.write_csv")
  return path
end

--- cli.plot(opts, make) -> path or nil: when --plot FILE was given, saves the figure that
-- make() returns (a wagner.Figure, or a result with :plot) to FILE and says so on stdout (on
-- stderr with --json, whose last stdout line is the JSON object).
function cli.plot(opts, make)
  if not opts.plot then return nil end
  local fig = make()
  local mt = getmetatable(fig)
  if not (type(mt) == "table" and mt.__name == "wagner.Figure") then fig = fig:plot {} end
  fig:save(opts.plot)
  local out = opts.json and io.stderr or io.stdout
  out:write("figure written to ", opts.plot, "\n")
  return opts.plot
end

--- cli.finish(opts, summary): prints the JSON line when asked.
function cli.finish(o, summary)
  if o.json then print(json.encode(summary)) end
end

return cli
