-- Reference entries for wagner.testing (the checks of `wagner test`, docs/guide-testing.md).
return {
  { name = "wagner.testing.near", sig = "wagner.testing.near(name, value, {rel =, abs =, expect =})",
    summary = "Records a number that must stay within max(abs, rel |expected|) of its baseline, or of expect when given.",
    text = [[At least one of rel and abs is required. With expect the check compares with that value
(a published number, a closed form) and has no baseline entry. Names are unique within a
script. Only in a script run by `wagner test`.]] },
  { name = "wagner.testing.equal", sig = "wagner.testing.equal(name, value)",
    summary = "Records an integer, a string or a boolean that must equal its baseline exactly.", text = "" },
  { name = "wagner.testing.truthy", sig = "wagner.testing.truthy(name, cond)",
    summary = "Records a condition that must hold (no baseline).", text = "" },
  { name = "wagner.testing.main", sig = "ok = wagner.testing.main(args)",
    summary = "What `wagner test [--update] [--junit FILE] [--jobs N] [DIR|FILE ...]` runs; true when every check passed.",
    text = [[Each script runs in its own wagner process. Baselines are baselines/<script>.json beside
each script: written on the first run, given new checks as they appear, rewritten with
--update, never overwritten otherwise. A baseline that is not valid JSON, of another format or
of another format version is refused before anything runs. The last line of the report is
"N passed, N failed".]] },
  { name = "wagner.testing._child", sig = "wagner.testing._child(script, result)",
    summary = "Internal: runs one script in a child process of `wagner test`, writing its checks to result (JSON).", text = "" },
}
