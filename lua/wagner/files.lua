--- wagner.files (internal): reading and writing whole text files with errors that name the
-- calling function and the file. Used by the library's save / load / csv functions and by
-- wagner.cli; not part of the wagner table.
local json = require "wagner.json"
local core = require "wagner.core"

local M = {}

-- Errors are raised at `lvl` (default 3: the caller of the library function that called these),
-- so the message carries the user's script position, as the library's own errors do.
local function check_path(path, fn, lvl)
  if type(path) ~= "string" then
    error(string.format("%s: bad argument #1: file name (a string) expected, got %s", fn, type(path)), lvl + 1)
  end
end

--- files.read(path, fn) -> the file's text, or raises "<fn>: cannot open 'path': reason".
function M.read(path, fn, lvl)
  lvl = lvl or 3
  check_path(path, fn, lvl)
  local f, err = io.open(path, "rb")
  if not f then error(string.format("%s: cannot open '%s': %s", fn, path, err), lvl) end
  local text = f:read("a")
  f:close()
  return text
end

--- files.write(path, text, fn) -> true, or raises naming fn, the file and the reason. The text
-- goes to a temporary file in the same folder that is renamed into place once every write, the
-- flush and the close have succeeded (core.write_file, engine/core/fileio.c): a failed or
-- interrupted write leaves the old file whole.
function M.write(path, text, fn, lvl)
  lvl = lvl or 3
  check_path(path, fn, lvl)
  local ok, err = pcall(core.write_file, path, text, fn)
  if not ok then error(err, lvl) end
  return true
end

--- files.text_or_file(text, path, fn): text when path is nil, else writes it and returns true
-- (the convention of the csv methods).
function M.text_or_file(text, path, fn)
  if path == nil then return text end
  return M.write(path, text, fn, 4)
end

--- files.read_json(path, fn) -> the decoded value, or raises "<fn>: 'path' is not valid JSON: ...".
function M.read_json(path, fn)
  local text = M.read(path, fn, 4)
  local ok, t = pcall(json.decode, text)
  if not ok then
    error(string.format("%s: '%s' is not JSON (%s)", fn, path, (tostring(t):gsub("^wagner%.json%.decode: ", ""))), 3)
  end
  return t
end

--- files.csv_text(header, rows) -> CSV text: header a list of column names, rows lists of values
-- (numbers with 17 significant digits, integers as integers, anything else by tostring).
function M.csv_text(header, rows)
  local lines = { table.concat(header, ",") }
  for _, r in ipairs(rows) do
    local cells = {}
    for i, v in ipairs(r) do
      if math.type(v) == "float" then cells[i] = string.format("%.17g", v)
      else cells[i] = tostring(v) end
    end
    lines[#lines + 1] = table.concat(cells, ",")
  end
  return table.concat(lines, "\n") .. "\n"
end

return M
