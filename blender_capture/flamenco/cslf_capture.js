// SPDX-License-Identifier: GPL-3.0-or-later
// Flamenco 3 job type: a cslf light-field capture split into shards, then merged.
// Install: copy into the Manager's `scripts/` folder and restart the Manager.
// Every worker needs the cslf checkout at `cslf_root` (shared storage) and Blender with the
// python3-openimageio module. Not tested against a live Flamenco farm (see README.md).

const JOB_TYPE = {
  label: "cslf Light Field Capture",
  settings: [
    { key: "blendfile", type: "string", required: true, subtype: "file_path",
      description: "The .blend to capture", visible: "web" },
    { key: "cslf_root", type: "string", required: true, subtype: "dir_path",
      description: "cslf checkout on shared storage (holds blender_capture/capture_cli.py)" },
    { key: "output_dir", type: "string", required: true, subtype: "dir_path",
      description: "Capture directory (shards render into OUTPUT/shards/, merged into OUTPUT)" },
    { key: "angular", type: "int32", default: 8,
      description: "N: N x N samples per face (uniform), N along the box's longest side (proportional)" },
    { key: "spatial", type: "int32", default: 64, description: "W: W x W pixels per view" },
    { key: "samples", type: "int32", default: 0, description: "Cycles samples (0: the scene's)" },
    { key: "box", type: "string", default: "tight", choices: ["tight", "cube"] },
    { key: "box_object", type: "string", default: "",
      description: "Fit the box to this object (an empty or a mesh) instead of everything camera rays can hit (empty: off)" },
    { key: "face_samples", type: "string", default: "auto", choices: ["auto", "uniform", "proportional"],
      description: "Each face's sample grid (auto: proportional with a tight box, uniform with a cube)" },
    { key: "depth", type: "string", default: "float", choices: ["float", "half"] },
    { key: "denoise", type: "string", default: "off", choices: ["off", "oidn", "scene"],
      description: "off; oidn: OpenImageDenoise with albedo and normal passes (official Blender builds); scene: the scene's setting" },
    { key: "environment", type: "string", default: "auto", choices: ["auto", "always", "never"],
      description: "Environment map of the world (auto: when it is not one uniform colour); shard 1 renders it" },
    { key: "environment_size", type: "int32", default: 1024,
      description: "Environment map width in pixels (even; height = width / 2)" },
    { key: "budget", type: "string", default: "",
      description: "Memory budget of the packed light field, e.g. 400MB, 1.5GiB (empty: off). A pilot task measures the scene first and chooses each face's sample grid and W; angular, spatial and face_samples are then not used" },
    { key: "shards", type: "int32", default: 8, description: "Number of shard tasks" },
    { key: "python", type: "string", default: "python3", description: "Python 3 for the merge task" },
  ],
};

function compileJob(job) {
  const s = job.settings;
  const cli = path.join(s.cslf_root, "blender_capture", "capture_cli.py");
  const shardDir = path.join(s.output_dir, "shards");
  const budget = (s.budget || "").trim();
  const common = ["--box", s.box, "--depth", s.depth, "--denoise", s.denoise || "off",
                  "--environment", s.environment, "--environment-size", String(s.environment_size)];
  if (budget) {
    // the budget chooses N, W and the grids: --budget excludes --angular, --spatial, --face-samples
    common.push("--budget", budget);
  } else {
    common.push("--angular", String(s.angular), "--spatial", String(s.spatial));
    if (s.face_samples && s.face_samples !== "auto") common.push("--face-samples", s.face_samples);
  }
  if (s.samples > 0) common.push("--samples", String(s.samples));
  if ((s.box_object || "").trim()) common.push("--box-object", s.box_object.trim());

  // --budget: the pilot (not sharded) runs once, before the shards, which reuse it and its
  // plan (shardDir/pilot/plan.json)
  // One headless Blender running the capture script with these capture arguments.
  const captureCommand = (args) => author.Command("blender-render", {
    exe: "{blender}",
    exeArgs: "{blenderArgs}",
    argsBefore: ["--factory-startup"],
    blendfile: s.blendfile,
    args: ["--python-exit-code", "1", "--python", cli, "--", "capture", "-o", shardDir]
      .concat(args, common),
  });
  let pilot = null;
  if (budget) {
    pilot = author.Task("budget-pilot", "blender");
    pilot.addCommand(captureCommand(["--pilot-only"]));
    job.addTask(pilot);
  }

  const renderTasks = [];
  for (let k = 1; k <= s.shards; k++) {
    const task = author.Task(`capture-shard-${k}-of-${s.shards}`, "blender");
    task.addCommand(captureCommand(["--shard", `${k}/${s.shards}`]));
    if (pilot) task.addDependency(pilot);
    job.addTask(task);
    renderTasks.push(task);
  }

  const merge = author.Task("merge", "misc");
  merge.addCommand(author.Command("exec", {
    exe: s.python,
    args: [cli, "merge", shardDir, "-o", s.output_dir, "--move"],
  }));
  for (const t of renderTasks) merge.addDependency(t);
  job.addTask(merge);
}
