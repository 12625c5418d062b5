// The Flamenco job type without a Flamenco: runs blender_capture/flamenco/cslf_capture.js in
// a sandbox whose `author` and `path` stand in for the Manager's, compiles jobs and checks
// every task's command line (a real Manager and Worker cannot be installed here: the Go module
// proxy refuses Flamenco's modules). node flamenco_dry_run.js JOBTYPE.js
"use strict";
const assert = require("assert");
const fs = require("fs");
const vm = require("vm");
const posix = require("path").posix;

function compile(source, settings) {
  const tasks = [];
  const author = {
    Command: (type, params) => ({ type, params }),
    Task: (name, type) => {
      const t = { name, type, commands: [], deps: [],
                  addCommand(c) { this.commands.push(c); }, addDependency(d) { this.deps.push(d.name); } };
      return t;
    },
  };
  const job = { settings, addTask: (t) => tasks.push(t) };
  const sandbox = { author, path: posix, JOB_TYPE: undefined };
  vm.createContext(sandbox);
  vm.runInContext(source + "\nthis.JOB_TYPE = JOB_TYPE; this.compileJob = compileJob;", sandbox);
  const defaults = {};
  for (const s of sandbox.JOB_TYPE.settings) if ("default" in s) defaults[s.key] = s.default;
  sandbox.compileJob(Object.assign(job, { settings: Object.assign(defaults, settings) }));
  return JSON.parse(JSON.stringify(tasks));  // plain data of this realm, not the sandbox's
}

const source = fs.readFileSync(process.argv[2], "utf8");
const base = { blendfile: "/farm/scene.blend", cslf_root: "/farm/cslf", output_dir: "/farm/cap" };

// three shards: one blender-render task each, then a merge that depends on all of them
let tasks = compile(source, Object.assign({ shards: 3, samples: 16 }, base));
assert.deepStrictEqual(tasks.map((t) => t.name),
                       ["capture-shard-1-of-3", "capture-shard-2-of-3", "capture-shard-3-of-3", "merge"]);
for (let k = 1; k <= 3; k++) {
  const c = tasks[k - 1].commands[0];
  assert.strictEqual(c.type, "blender-render");
  assert.strictEqual(c.params.exe, "{blender}");  // the farm's one pinned Blender
  assert.strictEqual(c.params.blendfile, "/farm/scene.blend");
  const a = c.params.args;
  assert.deepStrictEqual(a.slice(0, 8), ["--python-exit-code", "1", "--python",
                                         "/farm/cslf/blender_capture/capture_cli.py", "--", "capture", "-o",
                                         "/farm/cap/shards"]);
  const opt = (name) => a[a.indexOf(name) + 1];
  assert.strictEqual(opt("--shard"), `${k}/3`);
  assert.strictEqual(opt("--box"), "tight");
  assert.strictEqual(opt("--denoise"), "off");
  assert.strictEqual(opt("--samples"), "16");
  assert.strictEqual(opt("--angular"), "8");
  assert.strictEqual(opt("--spatial"), "64");
  assert.ok(!a.includes("--face-samples"), "auto passes no --face-samples");
  assert.ok(!a.includes("--box-object"), "no box object: the box fits the scene");
  assert.deepStrictEqual(tasks[k - 1].deps, []);
}
const merge = tasks[3];
assert.deepStrictEqual(merge.deps, ["capture-shard-1-of-3", "capture-shard-2-of-3", "capture-shard-3-of-3"]);
assert.deepStrictEqual(merge.commands[0].params.args,
                       ["/farm/cslf/blender_capture/capture_cli.py", "merge", "/farm/cap/shards", "-o", "/farm/cap", "--move"]);

// a budget: one --pilot-only task first, the shards depend on it and pass --budget, not N or W
tasks = compile(source, Object.assign({ shards: 2, budget: "400MB", denoise: "oidn" }, base));
assert.deepStrictEqual(tasks.map((t) => t.name), ["budget-pilot", "capture-shard-1-of-2", "capture-shard-2-of-2", "merge"]);
assert.ok(tasks[0].commands[0].params.args.includes("--pilot-only"));
for (const t of tasks.slice(1, 3)) {
  const a = t.commands[0].params.args;
  assert.deepStrictEqual(t.deps, ["budget-pilot"]);
  assert.strictEqual(a[a.indexOf("--budget") + 1], "400MB");
  assert.strictEqual(a[a.indexOf("--denoise") + 1], "oidn");
  assert.ok(!a.includes("--angular") && !a.includes("--spatial"));
  assert.ok(!a.includes("--samples"), "0 samples: the scene's");
}
// a box object: every shard fits the same box (the pilot too)
tasks = compile(source, Object.assign({ shards: 2, budget: "1MB", box_object: " Subject box " }, base));
for (const t of tasks.slice(0, 3)) {
  const a = t.commands[0].params.args;
  assert.strictEqual(a[a.indexOf("--box-object") + 1], "Subject box");
}
console.log("FLAMENCO DRY RUN OK");
