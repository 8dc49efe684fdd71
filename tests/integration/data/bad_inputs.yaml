# The bad-input catalogue: every input Vantage must refuse (or accept as documented), with the
# exit code and the words of the message. tests/integration/test_bad_inputs.cpp runs each case as
# a user would (the `vantage` command, files written to a fresh folder); scripts/gen-docs renders
# docs/errors.md from `means` and `fix`. Placeholders: {dir} the case's folder, {src} the source
# tree, {meshes} tests/core/data/meshes.
#
#   - name: a_short_id
#     files: {name: content}   # written into {dir} first
#     args: validate {dir}/c.yaml
#     exit: 2                  # 0 success, 2 error, 64 usage
#     expect: [words of the message, ...]
#     means: what went wrong        fix: what to do
cases:
# --- the config file itself -----------------------------------------------------------------
- name: config_missing
  args: validate {dir}/nope.yaml
  exit: 2
  expect: ["nope.yaml: cannot open config file (no such file)"]
  means: the config file does not exist
  fix: check the path (relative paths are relative to the working directory)
- name: config_is_a_directory
  args: validate {dir}
  exit: 2
  expect: ["is a directory, not a config file"]
  means: a folder was given where a YAML file belongs
  fix: name the YAML file, e.g. configs/thesis.yaml
- name: config_is_dev_zero
  args: validate /dev/zero
  exit: 2
  expect: ["/dev/zero: is not a regular file"]
  means: a device or pipe was given as the config (it would never end)
  fix: give a YAML file
- name: config_is_dev_urandom
  args: validate /dev/urandom
  exit: 2
  expect: ["/dev/urandom: is not a regular file"]
  means: a device was given as the config
  fix: give a YAML file
- name: config_binary
  files: {c.yaml: "seed: 1\n\0\0\0"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["holds binary data (a NUL byte)"]
  means: the file is not text (a compiled file, an image?)
  fix: give the YAML config
- name: config_syntax
  files: {c.yaml: "scorer:\n  type: gaussian\n  sigma: [0.1\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:", "YAML syntax error"]
  means: the file is not valid YAML
  fix: correct the line and column the message names (brackets, indentation, colons)
- name: config_two_documents
  files: {c.yaml: "seed: 1\n---\nseed: 2\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:2:1: a second YAML document"]
  means: the file holds several YAML documents (separated by ---); only one would be read
  fix: keep one document per config file
- name: config_starts_with_comma
  files: {c.yaml: "# a config\n,target\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:2:1: YAML syntax error: unexpected ',' (a ',' outside [ ] or { } must be quoted)"]
  means: a comma outside a flow collection where no YAML rule takes it (yaml-cpp 0.7 would never return on it; found by fuzzing)
  fix: delete the comma, or quote the value
- name: sweep_starts_with_comma
  files: {s.yaml: ",\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["s.yaml:1:1: YAML syntax error: unexpected ','"]
  means: the sweep file's first token is a comma
  fix: delete the comma
- name: config_duplicate_top_key
  files: {c.yaml: "seed: 1\nname: a\nseed: 7\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:3:1: duplicate key 'seed' (first given at line 1)"]
  means: a key appears twice in one mapping; YAML readers keep one silently
  fix: delete one of the two lines
- name: config_duplicate_nested_key
  files: {c.yaml: "scorer:\n  sigma: 0.1\n  mu: 0.5\n  sigma: 0.3\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:4:3: duplicate key 'scorer.sigma' (first given at line 2)"]
  means: a key appears twice inside a block
  fix: delete one of the two lines
- name: config_key_is_a_mapping
  files: {c.yaml: "seed: 1\n{a: 1}: 2\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:2:1: a key in '(document)' is a mapping; keys are plain names"]
  means: a mapping or list written where a key belongs (YAML allows it; no Vantage file has such keys)
  fix: write the key as a plain name, quoted if it holds '{', '[' or ':'
- name: sweep_variant_key_is_a_mapping
  files: {s.yaml: "base: c.yaml\nvariants:\n  - {!name:: {camera.far_m: 3.0}}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["s.yaml:3:6: a key in 'variants[0]' is a mapping; keys are plain names"]
  means: a tag and a stray ':' turn a variant's key into a mapping (found by fuzz_sweep)
  fix: "write the variant as {name: ..., set: {...}}"
- name: config_alias_cycle
  files: {c.yaml: "seed: 1\nextra: &x [1, *x]\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:2:", "is an alias of a node that contains it"]
  means: an anchor is used inside the node it names, so the document has no end
  fix: move the alias out of its own anchor's node
- name: config_alias_bomb
  files: {c.yaml: "a: &a [x, x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\nc: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\ne: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["expands to more than 100000 nodes through its aliases"]
  means: nested aliases blow a small file up to millions of values
  fix: write the values out, or nest fewer aliases
- name: config_not_a_mapping
  files: {c.yaml: "- scorer\n- optimizer\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["the config must be a mapping of sections"]
  means: the file holds a list or a single value, not sections
  fix: "write `section: {key: value}` blocks (see docs/config-reference.md)"
- name: section_not_a_mapping
  files: {c.yaml: "camera: 42\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:1:9: camera = '42': expected a mapping of parameters"]
  means: a core section holds a value instead of its keys
  fix: "write the section as keys: camera: {hfov_deg: 54}"
- name: unknown_top_key
  files: {c.yaml: "scorr: gaussian\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["unknown key 'scorr'; did you mean 'scorer'?"]
  means: a top-level key Vantage does not know (a typo)
  fix: use one of the keys the message lists
- name: unknown_section_key
  files: {c.yaml: "camera:\n  hfov: 54\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["unknown key 'camera.hfov'; did you mean 'hfov_deg'?"]
  means: a key the section does not declare
  fix: use a key the message lists (vantage describe camera)
- name: unknown_plugin
  files: {c.yaml: "scorer: gausian\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["unknown scorer 'gausian'; did you mean 'gaussian'?; available: "]
  means: no plugin of that name is installed for the role
  fix: pick one of the available plugins (vantage plugins)
- name: unknown_plugin_key
  files: {c.yaml: "scorer:\n  type: gaussian\n  sigmaa: 0.2\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["unknown key 'scorer.sigmaa'; did you mean 'sigma'?"]
  means: a parameter the plugin does not declare
  fix: use one the message lists (vantage describe gaussian)
- name: wrong_type_number
  files: {c.yaml: "optimizer:\n  step_m: fast\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["optimizer.step_m = 'fast': expected a number"]
  means: a text where a number belongs
  fix: write a number
- name: wrong_type_int
  files: {c.yaml: "initializer:\n  n: 2.5\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["initializer.n = '2.5': expected an integer"]
  means: a fraction where a count belongs
  fix: write a whole number
- name: wrong_type_bool
  files: {c.yaml: "output:\n  save_map: perhaps\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["output.save_map = 'perhaps': expected a bool"]
  means: a switch holds something other than true/false
  fix: write true or false
- name: wrong_vector
  files: {c.yaml: "target:\n  center: [0, 1]\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["target.center = a list: expected a list of 3 numbers"]
  means: a position has the wrong number of coordinates
  fix: write [x, y, z]
- name: nan_position
  files: {c.yaml: "uav:\n  start_position: [.nan, 0, 1]\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["uav.start_position = [nan, 0, 1]. Violated constraint: three finite numbers"]
  means: a position holds NaN or infinity
  fix: write finite coordinates
- name: infinite_number
  files: {c.yaml: "scorer:\n  sigma: .inf\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["scorer.sigma = inf. Violated constraint: a finite number"]
  means: a parameter is infinite or NaN
  fix: write a finite number
- name: out_of_range
  files: {c.yaml: "scorer:\n  sigma: -0.1\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:2:10: scorer.sigma = -0.1. Violated constraint: in [0.0001, 10]"]
  means: a value outside the range the parameter declares
  fix: pick a value in the range
- name: bad_choice
  files: {c.yaml: "executor:\n  positioning: laser\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["executor.positioning = laser. Violated constraint: one of {gps, mocap, none, custom}"]
  means: a word the parameter does not accept
  fix: use one of the listed words
- name: zero_views
  files: {c.yaml: "termination:\n  max_views: 0\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["termination.max_views = 0. Violated constraint: in [1, 10000]"]
  means: a mission must fly at least one view
  fix: max_views >= 1
- name: int_too_large_for_the_member
  files: {c.yaml: "initializer:\n  n: 10000000000\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["initializer.n = 10000000000. Violated constraint: in [1, 3600]"]
  means: a count beyond what the parameter allows
  fix: pick a value in the range
# --- constraints across parameters -----------------------------------------------------------
- name: clamp_order
  files: {c.yaml: "map:\n  clamp_min: 0.5\n  clamp_max: 0.5\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["map.clamp_min = 0.5, map.clamp_max = 0.5. Violated constraint: clamp_min < clamp_max"]
  means: the clamping interval of the occupancy is empty
  fix: clamp_min below clamp_max
- name: far_before_near
  files: {c.yaml: "camera:\n  near_m: 2.0\n  far_m: 1.0\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["camera.far_m = 1, camera.near_m = 2. Violated constraint: far_m > near_m"]
  means: the camera's range is empty
  fix: far_m above near_m
- name: ray_step_larger_than_the_image
  files: {c.yaml: "camera:\n  width: 8\n  height: 8\n  ray_step_px: 10\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["Violated constraint: ray_step_px <= min(width, height)"]
  means: not a single ray fits in the image
  fix: a smaller ray_step_px or a larger image
- name: view_sphere_elevations
  files: {c.yaml: "initializer:\n  type: view_sphere\n  min_elevation_deg: 50\n  max_elevation_deg: 40\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:3:22: initializer.min_elevation_deg = 50, initializer.max_elevation_deg = 40. Violated constraint: min_elevation_deg < max_elevation_deg"]
  means: the elevation band is empty
  fix: min below max
- name: random_shell_radii
  files: {c.yaml: "initializer:\n  type: random_shell\n  min_radius_m: 2\n  max_radius_m: 1\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["Violated constraint: min_radius_m <= max_radius_m"]
  means: the shell's radii are swapped
  fix: min_radius_m at most max_radius_m
- name: random_shell_elevations
  files: {c.yaml: "initializer:\n  type: random_shell\n  min_elevation_deg: 60\n  max_elevation_deg: 10\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["Violated constraint: min_elevation_deg <= max_elevation_deg"]
  means: the elevation band is swapped
  fix: min at most max
- name: circle_impossible
  files: {c.yaml: "initializer:\n  alpha_deg: 20\n  beta_deg: 15\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["Violated constraint: a circle satisfies Eq. 4.1-4.2"]
  means: no circle of views frames the object for these angles (the margin beta eats the field of view)
  fix: alpha/2 > beta and tau + alpha/2 - beta between 0 and 90 degrees
- name: workspace_inverted
  files: {c.yaml: "workspace:\n  min: [1, 1, 1]\n  max: [0, 2, 2]\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["workspace.min = [1, 1, 1], workspace.max = [0, 2, 2]. Violated constraint: min < max on every axis"]
  means: the workspace box is inverted or flat
  fix: min below max on x, y and z
- name: workspace_half_given
  files: {c.yaml: "workspace:\n  min: [0, 0, 0]\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["Violated constraint: min and max are given together"]
  means: only one corner of the workspace is given
  fix: give both min and max, or neither (the scene's)
- name: fcl_box_not_positive
  files: {c.yaml: "collision_checker:\n  type: fcl\n  shape: box\n  box_size_m: [0.5, -0.5, 0.1]\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["Violated constraint: box_size_m > 0 on every axis"]
  means: a box body with a non-positive edge
  fix: positive edges
- name: name_escapes_the_results_folder
  files: {c.yaml: "name: ../../x\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["name = ../../x. Violated constraint: name is a file name"]
  means: the mission name becomes a folder name (results/<name>) and would leave it
  fix: letters, digits, '.', '-', '_'
# --- the world: scenes, meshes, workspace ------------------------------------------------------
- name: scene_none_without_workspace
  files: {c.yaml: "scene: {name: none}\ntarget: {center: [0, 0, 1], radius_m: 0.1, height_m: 0.2}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["scene.name = none needs workspace.min and workspace.max"]
  means: without a scene nothing says where the UAV may fly
  fix: give workspace.min and workspace.max
- name: scene_none_without_target
  files: {c.yaml: "scene: {name: none}\nworkspace: {min: [-1, -1, 0], max: [1, 1, 2]}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["scene.name = none needs target.center, target.radius_m and target.height_m"]
  means: without a scene nothing says what to model
  fix: give the target's centre and rough size
- name: scene_none_with_environment_prior
  files: {c.yaml: "scene: {name: none}\nworkspace: {min: [-1, -1, 0], max: [1, 1, 2]}\ntarget: {center: [0, 0, 1], radius_m: 0.1, height_m: 0.2}\nmap: {prior: environment}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["map.prior = environment needs a scene"]
  means: the environment prior is the scene without the target
  fix: prior none, or a scene
- name: sim_uav_without_a_scene
  files: {c.yaml: "scene: {name: none}\nworkspace: {min: [-1, -1, 0.1], max: [1, 1, 2]}\ntarget: {center: [0, 0, 1], radius_m: 0.1, height_m: 0.2}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["executor 'sim_uav' failed to configure: sim_uav renders its captures from a simulated scene"]
  means: the simulated UAV needs a simulated world to capture
  fix: a scene, or an executor that brings its captures (replay)
- name: scene_file_not_named
  files: {c.yaml: "scene: {name: file}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["Violated constraint: name = file needs a file"]
  means: scene.name file without scene.file
  fix: set scene.file to a scene YAML file
- name: scene_file_missing
  files: {c.yaml: "scene: {name: file, file: nowhere.yaml}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["nowhere.yaml: cannot open scene file (no such file)"]
  means: the scene file does not exist
  fix: "check the path (relative to the config's folder)"
- name: scene_file_is_a_directory
  files: {c.yaml: "scene: {name: file, file: sub}\n", sub/keep: ""}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["is a directory, not a scene file"]
  means: a folder was given as the scene file
  fix: name the YAML file
- name: scene_file_duplicate_key
  files: {c.yaml: "scene: {name: file, file: s.yaml}\n", s.yaml: "floor: true\nfloor: false\nobjects: [{shape: box, target: true}]\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["s.yaml:2:1: duplicate key 'floor'"]
  means: a key twice in the scene file
  fix: delete one
- name: scene_file_unknown_key
  files: {c.yaml: "scene: {name: file, file: s.yaml}\n", s.yaml: "flor: true\nobjects: [{shape: box, target: true}]\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["unknown key 'flor'; did you mean 'floor'? (a scene file accepts: workspace_min, workspace_max, floor, objects)"]
  means: a key a scene file does not know
  fix: use one the message lists (docs/scenes.md)
- name: scene_file_without_objects
  files: {c.yaml: "scene: {name: file, file: s.yaml}\n", s.yaml: "floor: true\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["'objects' must be a non-empty list of objects"]
  means: a scene without objects
  fix: list the objects, one with target true
- name: scene_file_two_targets
  files: {c.yaml: "scene: {name: file, file: s.yaml}\n", s.yaml: "objects:\n  - {shape: box, target: true}\n  - {shape: box, target: true, position: [1, 0, 0]}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["exactly one object needs 'target: true' (found 2)"]
  means: the object to model is ambiguous
  fix: mark exactly one object as the target
- name: scene_file_negative_size
  files: {c.yaml: "scene: {name: file, file: s.yaml}\n", s.yaml: "objects:\n  - {shape: box, size: [0.2, -0.2, 0.2], target: true}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["objects[0].size = [0.2, -0.2, 0.2]. Violated constraint: size > 0 on every axis"]
  means: an object with a negative or zero size
  fix: positive sizes
- name: scene_file_nan_position
  files: {c.yaml: "scene: {name: file, file: s.yaml}\n", s.yaml: "objects:\n  - {shape: box, position: [0, .nan, 0], target: true}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["objects[0].position = [0, nan, 0]. Violated constraint: three finite numbers"]
  means: an object placed at NaN or infinity
  fix: finite coordinates
- name: scene_file_mesh_scale_huge
  files: {c.yaml: "scene: {name: file, file: s.yaml}\n", s.yaml: "objects:\n  - {shape: mesh, mesh: {meshes}/tetra.ply, scale: 1e308, target: true}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["objects[0].scale = 1e+308. Violated constraint: in [0, 10000]"]
  means: a mesh scale that makes the object astronomically large
  fix: the factor from the file's units to metres (0.001 for millimetres)
- name: scene_file_object_too_large
  files: {c.yaml: "scene: {name: file, file: s.yaml}\n", s.yaml: "objects:\n  - {shape: mesh, mesh: {meshes}/tetra.ply, scale: 5000, target: true}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["objects[0] ('object') would span", "check its scale, size and position"]
  means: an object kilometres across
  fix: check the scale and the file's units
- name: scene_file_mesh_missing
  files: {c.yaml: "scene: {name: file, file: s.yaml}\n", s.yaml: "objects:\n  - {shape: mesh, mesh: nowhere.ply, target: true}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["nowhere.ply' does not exist"]
  means: the mesh file does not exist
  fix: check the path (relative to the scene file)
- name: object_mesh_missing
  args: validate {src}/configs/thesis.yaml --set scene.object_mesh=no/such/mesh.ply
  exit: 2
  expect: ["mesh file 'no/such/mesh.ply' does not exist"]
  means: the mesh replacing the target does not exist
  fix: check the path, or run scripts/fetch-meshes
- name: object_mesh_truncated_binary_ply
  args: validate {src}/configs/thesis.yaml --set scene.object_mesh={meshes}/truncated_binary.ply
  exit: 2
  expect: ["truncated_binary.ply", "is out of range"]
  means: a binary PLY cut short (a face refers to a vertex the file does not have)
  fix: re-export or re-download the mesh
- name: object_mesh_header_cut
  args: validate {src}/configs/thesis.yaml --set scene.object_mesh={meshes}/header_cut.ply
  exit: 2
  expect: ["header_cut.ply' is broken: the PLY header has no 'end_header'"]
  means: a PLY file cut inside its header
  fix: re-export or re-download the mesh
- name: object_mesh_count_beyond_the_file
  args: validate {src}/configs/thesis.yaml --set scene.object_mesh={meshes}/broken.ply
  exit: 2
  expect: ["broken.ply' is broken: its header declares 100000000 vertex, which need at least 800000000 bytes"]
  means: a PLY header that declares more data than the file holds (truncated or corrupt)
  fix: re-export or re-download the mesh
- name: object_mesh_bad_index
  args: validate {src}/configs/thesis.yaml --set scene.object_mesh={meshes}/bad_index.ply
  exit: 2
  expect: ["bad_index.ply", "is out of range"]
  means: a face refers to a vertex that does not exist
  fix: repair the mesh (MeshLab, Blender)
- name: object_mesh_truncated_stl
  args: validate {src}/configs/thesis.yaml --set scene.object_mesh={meshes}/truncated.stl
  exit: 2
  expect: ["truncated.stl' is broken: its header declares 1000 triangles"]
  means: a binary STL cut short
  fix: re-export the mesh
- name: object_mesh_without_faces
  args: validate {src}/configs/thesis.yaml --set scene.object_mesh={meshes}/points_only.ply
  exit: 2
  expect: ["points_only.ply", "no faces"]
  means: the file is a point cloud, not a mesh
  fix: give a mesh (triangles); reconstruct one from the points first
- name: start_outside_the_workspace
  args: validate {src}/configs/thesis.yaml --set uav.start_position=[10,0,1]
  exit: 2
  expect: ["--set uav.start_position: uav.start_position = [10, 0, 1] lies outside the workspace"]
  means: the UAV would start where it may not fly
  fix: a start inside the workspace (the scene's, or workspace.min/max)
- name: target_outside_the_workspace
  args: validate {src}/configs/thesis.yaml --set target.center=[0,0,50]
  exit: 2
  expect: ["the target's centre [0, 0, 50] lies outside the workspace"]
  means: the object to model is outside the space the UAV may fly in
  fix: the target's centre inside the workspace
- name: target_volume_too_large
  args: validate {src}/configs/thesis.yaml --set target.radius_m=10 --set target.height_m=10 --set target.scale=10
  exit: 2
  expect: ["the target volume", "more than budget.max_target_cells", "shrink target.radius_m"]
  means: the target volume holds more map cells than a mission can count
  fix: a smaller target, a coarser map.resolution_m, or a larger budget.max_target_cells
- name: exhaustive_grid_too_large
  args: validate {src}/configs/thesis.yaml --set optimizer=exhaustive_grid --set optimizer.n=200 --set initializer.n=3600
  exit: 2
  expect: ["exhaustive_grid (3600 initial views x 200^3) would need 2.88e+10 views per step, more than budget.max_views_per_step"]
  means: the grid would score more views per step than the budget allows (and memory would run out)
  fix: lower optimizer.n or initializer.n, or raise budget.max_views_per_step
- name: random_search_too_large
  args: validate {src}/configs/thesis.yaml --set optimizer=random_search --set optimizer.budget=9000000
  exit: 2
  expect: ["random_search would need 9e+06 views per step, more than budget.max_views_per_step"]
  means: the search would score more views per step than the budget allows
  fix: lower optimizer.budget, or raise budget.max_views_per_step
- name: memory_budget
  args: validate {src}/configs/thesis.yaml --set map.resolution_m=0.002 --set budget.max_target_cells=1e12 --set budget.memory_mb=100
  exit: 2
  expect: ["more than budget.memory_mb = 100"]
  means: a map snapshot or distance field would need more memory than the budget
  fix: coarser map, smaller workspace or target, or a larger budget.memory_mb
# --- plugins -----------------------------------------------------------------------------------
- name: robust_of_robust
  args: "validate {src}/configs/thesis.yaml --set \"scorer={type: robust, inner: robust}\""
  exit: 2
  expect: ["the inner scorer cannot be robust itself"]
  means: a decorator wrapped in itself
  fix: an inner scorer that is not robust
- name: nested_plugin_unknown
  args: "validate {src}/configs/thesis.yaml --set \"scorer={type: robust, inner: nope}\""
  exit: 2
  expect: ["unknown scorer 'nope'"]
  means: the inner plugin is not installed
  fix: one of the available scorers
- name: nested_plugin_not_a_plugin
  args: "validate {src}/configs/thesis.yaml --set \"scorer={type: robust, inner: [1, 2]}\""
  exit: 2
  expect: ["scorer.inner = a list: expected a plugin"]
  means: a nested plugin given as a list
  fix: "a name or {type: NAME, ...parameters}"
- name: replay_without_run
  args: validate {src}/configs/thesis.yaml --set executor=replay
  exit: 2
  expect: ["executor.run = . Violated constraint: run is set"]
  means: the replay executor needs a recorded run folder
  fix: set executor.run
- name: replay_run_missing
  args: "validate {src}/configs/thesis.yaml --set \"executor={type: replay, run: {dir}/nowhere}\""
  exit: 2
  expect: ["nowhere/clouds/poses.csv: cannot open the capture log"]
  means: the folder is not a recorded run (no clouds/poses.csv)
  fix: a run folder written with output.save_clouds true
- name: replay_log_broken
  files: {rec/clouds/poses.csv: "file,kind\n"}
  args: "validate {src}/configs/thesis.yaml --set \"executor={type: replay, run: {dir}/rec}\""
  exit: 2
  expect: ["poses.csv:1: not a Vantage capture log of this version"]
  means: the capture log is not one Vantage wrote (or from another version)
  fix: record the run again with this version
- name: describe_unknown
  args: describe nothing_like_it
  exit: 2
  expect: ["no plugin named 'nothing_like_it'; available:"]
  means: no plugin, section or output table of that name
  fix: vantage plugins lists the names
- name: plugin_path_missing
  args: --plugin-path {dir}/none plugins
  exit: 2
  expect: ["--plugin-path {dir}/none: no such folder"]
  means: the extra plugin folder does not exist
  fix: check the path
- name: skipped_library_named
  files: {p/vantage_scorer_junk.so: "\u007fELF junk"}
  args: --plugin-path {dir}/p validate {src}/configs/thesis.yaml --set scorer=junk
  exit: 2
  expect: ["unknown scorer 'junk'", "vantage_scorer_junk.so' was skipped"]
  means: the plugin's library is broken (not a loadable library, another ABI)
  fix: rebuild the plugin against this Vantage (the warning says why it was skipped)
- name: plugin_throws_while_working
  args: "--plugin-path {test_plugins}/throws run {src}/configs/thesis.yaml --out {dir}/run --set termination.max_views=1 --set output.save_clouds=false --set \"modeler={type: test_modeler_throws}\""
  exit: 2
  expect: ["modeler 'test_modeler_throws' failed while modelling the captures: the disk is full"]
  means: a plugin's own code threw while it worked (here a test modeller's build); the run's summary.json records it as the reason the run failed
  fix: report it to the plugin's author with the command line; the message names the plugin and what it was doing
- name: scorer_throws_inside_the_optimizer
  args: "--plugin-path {test_plugins}/throws run {src}/configs/thesis.yaml --out {dir}/run --set termination.max_views=1 --set output.save_clouds=false --set \"scorer={type: test_scorer_throws_later}\""
  exit: 2
  expect: ["scorer 'test_scorer_throws_later' failed while scoring views for the optimizer: the GPU went away"]
  means: a scorer threw while the optimizer searched with it; the scorer is named, not the optimizer that called it
  fix: report it to the scorer's author with the command line
- name: inner_scorer_throws
  args: "--plugin-path {test_plugins}/throws run {src}/configs/thesis.yaml --out {dir}/run --set termination.max_views=1 --set output.save_clouds=false --set \"scorer={type: robust, inner: {type: test_scorer_throws_later}}\""
  exit: 2
  expect: ["scorer 'test_scorer_throws_later' (scorer.inner) failed while scoring views: the GPU went away"]
  means: a scorer inside another (here robust's inner one) threw; the inner scorer is named by its config key
  fix: report it to the inner scorer's author with the command line
- name: collision_checker_throws_inside_the_planner
  args: "--plugin-path {test_plugins}/throws run {src}/configs/thesis.yaml --out {dir}/run --set termination.max_views=1 --set output.save_clouds=false --set \"collision_checker={type: test_collision_throws}\""
  exit: 2
  expect: ["collision_checker 'test_collision_throws' failed while checking a segment for the path planner: the map server is down"]
  means: a collision checker threw while the path planner checked a segment with it; the checker is named, not the planner
  fix: report it to the checker's author with the command line
# --- the command line --------------------------------------------------------------------------
- name: set_without_equals
  args: validate {src}/configs/thesis.yaml --set scorer.sigma
  exit: 2
  expect: ["--set scorer.sigma: expected key.path=value"]
  means: an override without a value
  fix: --set key.path=value
- name: set_bad_yaml
  args: "validate {src}/configs/thesis.yaml --set \"scorer={type: [}\""
  exit: 2
  expect: ["--set scorer", "YAML syntax error"]
  means: the override's value is not YAML
  fix: quote it for the shell and check brackets
- name: set_empty_component
  args: validate {src}/configs/thesis.yaml --set scorer..sigma=1
  exit: 2
  expect: ["empty component in key"]
  means: two dots in a row in an override's key
  fix: one dot between keys
- name: set_twice
  args: validate {src}/configs/thesis.yaml --set scorer.sigma=0.2 --set scorer.sigma=0.3
  exit: 2
  expect: ["--set scorer.sigma is given twice (0.2, then 0.3)"]
  means: the same key overridden twice; one would be lost
  fix: give each key once
- name: set_seed_and_seed_option
  args: validate {src}/configs/thesis.yaml --set seed=3 --seed 4
  exit: 2
  expect: ["--set seed is given twice"]
  means: the seed given twice
  fix: one of --seed or --set seed
- name: set_key_then_block_keeps_the_key
  args: validate {src}/configs/thesis.yaml --set optimizer.n=8 --set optimizer=exhaustive_grid --print
  exit: 0
  expect: ["type: exhaustive_grid", "n: 8", "valid"]
  means: (accepted) a block replaced after a key was set inside it keeps the key, whatever the order
  fix: nothing to fix
- name: seed_too_large
  args: validate {src}/configs/thesis.yaml --seed 99999999999999999999
  exit: 2
  expect: ["--seed 99999999999999999999: too large"]
  means: a seed beyond 64 bits (it would be cut silently)
  fix: a seed below 2^64
- name: seed_negative
  args: validate {src}/configs/thesis.yaml --seed=-1
  exit: 2
  expect: ["--seed -1: expected a non-negative integer"]
  means: a negative seed
  fix: a non-negative integer
- name: seed_not_a_number
  args: validate {src}/configs/thesis.yaml --seed abc
  exit: 2
  expect: ["--seed abc: expected a non-negative integer"]
  means: the seed is not a number
  fix: a non-negative integer
- name: set_seed_negative
  args: validate {src}/configs/thesis.yaml --set seed=-3
  exit: 2
  expect: ["seed = -3. Violated constraint: >= 0"]
  means: a negative seed in the config
  fix: a non-negative integer
- name: usage_no_subcommand
  args: ""
  exit: 64
  expect: ["vantage: error:", "A subcommand is required"]
  means: vantage needs a command (run, validate, ...)
  fix: vantage --help lists them
- name: usage_unknown_option
  args: run {src}/configs/thesis.yaml --fast
  exit: 64
  expect: ["vantage: error:", "--fast"]
  means: an option the command does not have
  fix: vantage run --help lists the options
- name: usage_unknown_subcommand
  args: fly {src}/configs/thesis.yaml
  exit: 64
  expect: ["vantage: error:"]
  means: no such command
  fix: vantage --help lists the commands
- name: usage_missing_argument
  args: run
  exit: 64
  expect: ["vantage: error:", "config is required"]
  means: the command needs an argument
  fix: vantage run CONFIG
- name: usage_bad_log_level
  args: --log-level loud plugins
  exit: 64
  expect: ["vantage: error:", "loud"]
  means: an unknown log level
  fix: trace, debug, info, warn, error or off
- name: usage_variant_set_before_variant
  args: run {src}/configs/thesis.yaml --variant-set modeler.method=none --variant {dir}/a
  exit: 64
  expect: ["vantage: error:", "'modeler.method=none' comes before any --variant"]
  means: a --variant-set overrides the --variant before it, and there is none
  fix: --variant DIR first, then its --variant-set overrides
- name: usage_variant_set_outside_the_modeller
  args: run {src}/configs/thesis.yaml --variant {dir}/a --variant-set scorer.sigma=0.2
  exit: 64
  expect: ["vantage: error:", "may change only the modeller"]
  means: a variant models the same flight, so only modeler keys may differ
  fix: a separate run (or a sweep) for another scorer, planner or scene
- name: variant_into_the_same_folder
  args: run {src}/configs/thesis.yaml --out {dir}/a --variant {dir}/a
  exit: 2
  expect: ["two runs would write the same folder"]
  means: the variant and the run (or two variants) name one folder
  fix: a folder for each run
- name: usage_bad_jobs
  args: sweep {dir}/s.yaml --out {dir}/o --jobs -1
  exit: 64
  expect: ["vantage: error:", "--jobs"]
  means: a negative number of jobs
  fix: 0 (the cores) or more
- name: usage_port_without_view
  args: run {src}/configs/thesis.yaml --port 9000
  exit: 64
  expect: ["vantage: error:", "--port requires --view"]
  means: --port and --bind set where the live page is served, which only --view does
  fix: add --view (or drop --port)
- name: usage_port_out_of_range
  args: run {src}/configs/thesis.yaml --view --port 70000
  exit: 64
  expect: ["vantage: error:", "--port", "70000"]
  means: a TCP port is 0 to 65535
  fix: a free port, or 0 for any free one
# --- run folders ---------------------------------------------------------------------------------
- name: run_folder_not_empty
  files: {out/summary.json: "{}"}
  args: run {src}/configs/thesis.yaml --out {dir}/out
  exit: 2
  expect: ["--out {dir}/out: the folder already holds files (a previous run?)", "--overwrite"]
  means: the run folder holds an earlier run; writing into it would mix two runs' files
  fix: another --out, or --overwrite to clear it first
- name: run_folder_is_a_file
  files: {out: "x"}
  args: run {src}/configs/thesis.yaml --out {dir}/out
  exit: 2
  expect: ["--out {dir}/out: exists and is not a folder"]
  means: --out names a file
  fix: a folder path
- name: overwrite_refuses_a_foreign_folder
  files: {out/thesis.tex: "precious"}
  args: run {src}/configs/thesis.yaml --out {dir}/out --overwrite
  exit: 2
  expect: ["--overwrite clears only a Vantage run folder"]
  means: --overwrite never deletes a folder that is not a Vantage run
  fix: another --out
# --- sweeps ----------------------------------------------------------------------------------------
- name: sweep_missing
  args: sweep {dir}/nope.yaml --out {dir}/o
  exit: 2
  expect: ["nope.yaml: cannot open sweep file (no such file)"]
  means: the sweep file does not exist
  fix: check the path
- name: sweep_seeds_empty
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nseeds: []\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["s.yaml:2:8: seeds = []: give at least one seed"]
  means: an empty list of seeds (it would silently run seed 1)
  fix: list seeds, or leave 'seeds' out for seed 1
- name: sweep_seeds_count_zero
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nseeds: {count: 0}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["seeds.count = 0. Violated constraint: >= 1"]
  means: no seed to run
  fix: count >= 1
- name: sweep_seeds_count_negative
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nseeds: {count: -1}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["seeds.count = '-1': expected a non-negative integer"]
  means: a negative count
  fix: a count >= 1
- name: sweep_seed_not_a_number
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nseeds: [a]\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["seeds[0] = 'a': expected a non-negative integer"]
  means: a seed that is not a number
  fix: non-negative integers
- name: sweep_seed_twice
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nseeds: [1, 2, 1]\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["seed 1 is listed twice"]
  means: the same seed twice (one run would be counted twice)
  fix: each seed once
- name: sweep_seeds_count_beyond_max_runs
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nseeds: {count: 100000000}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["seeds.count = 100000000: more than max_runs = 100000"]
  means: more runs than a sweep file allows by default (memory grows with the runs)
  fix: fewer seeds, or max_runs to mean it
- name: sweep_grid_beyond_max_runs
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nmax_runs: 10\naxes:\n  scorer.sigma: [0.1, 0.2, 0.3, 0.4]\n  initializer.n: [6, 12, 24]\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["the axes, variants and seeds make 12 x 1 x 1 runs, more than max_runs = 10"]
  means: the grid expands to more runs than max_runs
  fix: fewer values, or a larger max_runs
- name: sweep_variant_set_not_a_mapping
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nvariants:\n  - {name: a, set: 3}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["a variant's 'set' must map dotted keys to values"]
  means: a variant's set is not a mapping (it would be ignored)
  fix: "set: {key.path: value}"
- name: sweep_variant_without_name
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nvariants:\n  - {set: {seed: 3}}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["a variant needs a name"]
  means: a variant without a name
  fix: give each variant a name
- name: sweep_variant_names_twice
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nvariants:\n  - {name: a}\n  - {name: a}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["two variants are named 'a'"]
  means: two variants with one name (their runs would share ids)
  fix: distinct names
- name: sweep_unknown_key
  files: {s.yaml: "base: {src}/configs/thesis.yaml\naxis: {seed: [1]}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["unknown key 'axis' (a sweep accepts:"]
  means: a key a sweep file does not know
  fix: use one the message lists (docs/ablation.md)
- name: sweep_name_escapes
  files: {s.yaml: "name: ../../x\nbase: {src}/configs/thesis.yaml\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["name = '../../x': a sweep's name must be a file name"]
  means: the sweep's name becomes file names
  fix: letters, digits, '.', '-', '_'
- name: sweep_without_base
  files: {s.yaml: "seeds: [1]\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["'base' (the mission config) is required"]
  means: the sweep names no mission config
  fix: "base: path/to/config.yaml"
- name: sweep_base_missing
  files: {s.yaml: "base: nowhere.yaml\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["run 'seed_1", "nowhere.yaml: cannot open config file"]
  means: the base config does not exist (relative to the sweep file's folder)
  fix: check the path
- name: sweep_axis_empty
  files: {s.yaml: "base: {src}/configs/thesis.yaml\naxes:\n  scorer.sigma: []\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["axis 'scorer.sigma' needs a non-empty list of values"]
  means: an axis without values
  fix: list its values
- name: sweep_zip_unequal
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nmode: zip\naxes:\n  scorer.sigma: [0.1, 0.2]\n  initializer.n: [6]\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["mode zip needs axes of equal length"]
  means: zip pairs the axes' values, so they need one length
  fix: equal lengths, or mode grid
- name: sweep_exclude_not_an_axis
  files: {s.yaml: "base: {src}/configs/thesis.yaml\naxes:\n  scorer.sigma: [0.1]\nexclude:\n  - {seed: 1}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["exclude names 'seed', which is not an axis"]
  means: a filter on a key that is not swept
  fix: name an axis (or variant)
- name: sweep_run_breaks_a_constraint
  args: sweep {src}/tests/integration/data/constraint_sweep.yaml --out {dir}/o
  exit: 2
  expect: ["run 'inverted__seed_1", "Violated constraint: min_elevation_deg < max_elevation_deg"]
  means: one run of the sweep is invalid; the sweep is refused before any run
  fix: correct the run's values
- name: sweep_run_with_a_broken_mesh
  files: {s.yaml: "base: {src}/configs/thesis.yaml\nvariants:\n  - {name: good}\n  - {name: bad, set: {scene.object_mesh: '{meshes}/broken.ply'}}\n"}
  args: sweep {dir}/s.yaml --out {dir}/o
  exit: 2
  expect: ["run 'bad__seed_1", "broken.ply' is broken"]
  means: a run's mesh is broken; found before any run starts
  fix: repair or replace the mesh
- name: sweeps_share_a_name
  files: {a.yaml: "name: same\nbase: {src}/configs/thesis.yaml\n", b.yaml: "name: same\nbase: {src}/configs/thesis.yaml\nseeds: [2]\n"}
  args: sweep {dir}/a.yaml {dir}/b.yaml --out {dir}/o
  exit: 2
  expect: ["sweeps 'same' and 'same' would both write to", "each sweep needs a folder of its own"]
  means: two sweep files of one pool have the same name, so both would go to DIR/<name>; refused before any run
  fix: give each sweep file its own `name`
- name: sweeps_with_a_shard
  files: {a.yaml: "base: {src}/configs/thesis.yaml\n", b.yaml: "base: {src}/configs/thesis.yaml\n"}
  args: sweep {dir}/a.yaml {dir}/b.yaml --out {dir}/o --shard 0/2
  exit: 2
  expect: ["--shard and --slurm take one sweep file (got 2)"]
  means: shards and SLURM arrays split one sweep; a pool of several is not split
  fix: shard or submit each sweep on its own
- name: sweep_report_with_a_shard
  files: {s.yaml: "base: {src}/configs/thesis.yaml\n"}
  args: sweep {dir}/s.yaml --out {dir}/o --shard 0/2 --report
  exit: 2
  expect: ["--report with --shard or --slurm: a shard's report would hold only its own runs", "vantage report {dir}/o"]
  means: a report asked of one shard, which holds only that shard's runs
  fix: run `vantage report DIR` once every shard has finished
- name: report_of_a_folder_without_a_database
  files: {o/notes.txt: "a folder that is not a sweep's\n"}
  args: report {dir}/o --no-plots
  exit: 2
  expect: ["holds no sweep database (results.sqlite or shards/*.sqlite)"]
  means: the folder holds no sweep database (vantage report DIR reads DIR/results.sqlite and DIR/shards/*.sqlite)
  fix: give the folder a sweep wrote to (its --out)
- name: report_of_a_file_that_is_no_database
  files: {o/results.sqlite: "not a database\n"}
  args: report {dir}/o --no-plots
  exit: 2
  expect: ["results.sqlite' is not a sweep database: no runs table", "file is not a database"]
  means: results.sqlite is not an SQLite database of a sweep (a copy cut short, another file under its name); nothing is written
  fix: restore the file, or run the sweep again into a new --out
- name: shard_junk
  files: {s.yaml: "base: {src}/configs/thesis.yaml\n"}
  args: sweep {dir}/s.yaml --out {dir}/o --shard 0/2junk
  exit: 2
  expect: ["--shard 2junk: expected a non-negative integer"]
  means: a shard that is not i/N
  fix: --shard i/N with 0 <= i < N
- name: shard_out_of_range
  files: {s.yaml: "base: {src}/configs/thesis.yaml\n"}
  args: sweep {dir}/s.yaml --out {dir}/o --shard 2/2
  exit: 2
  expect: ["--shard 2/2: expected i/N with 0 <= i < N"]
  means: shard index not below the count
  fix: 0 <= i < N
- name: shard_without_slash
  files: {s.yaml: "base: {src}/configs/thesis.yaml\n"}
  args: sweep {dir}/s.yaml --out {dir}/o --shard 1
  exit: 2
  expect: ["--shard 1: expected i/N"]
  means: a shard without its count
  fix: --shard i/N
- name: lab_unknown
  args: lab check 6 --dir {dir}
  exit: 2
  expect: ["lab 6: no such lab (labs with a checker: 1, 2, 3, 4, 5)"]
  means: the lab has no checker (see vantage lab list)
  fix: vantage lab list; check a lab by its number
- name: lab_dir_missing
  args: lab check 1 --dir {dir}/nothing
  exit: 2
  expect: ["--dir {dir}/nothing: no such folder (the lab's build folder, e.g. build, holding plugins/)"]
  means: the checker looks for your plugins in the lab's build folder
  fix: build the lab (cmake -S . -B build && cmake --build build), then --dir build
- name: python_scorer_without_module
  files: {c.yaml: "scorer: {type: python}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["c.yaml:1:9: scorer", "Violated constraint: module names a Python module (e.g. my_gain)"]
  means: the python scorer needs the module that defines its gain
  fix: "scorer: {type: python, module: my_gain, path: folder/of/my_gain.py}"
- name: python_scorer_module_missing
  files: {c.yaml: "scorer: {type: python, module: no_such_gain, path: '{dir}'}\n"}
  args: validate {dir}/c.yaml
  exit: 2
  expect: ["python scorer: cannot import 'no_such_gain'", "ModuleNotFoundError: No module named 'no_such_gain'"]
  means: the module is not in `path` nor on Python's own path
  fix: set path to the folder holding no_such_gain.py (relative to the current folder)
- name: describe_ambiguous_markdown
  args: describe python --markdown
  exit: 2
  expect: ["plugins of several roles are named 'python'; say which: initializer/python or scorer/python"]
  means: a README table needs one plugin, and two roles have one by that name
  fix: vantage describe scorer/python --markdown
- name: python_initializer_raises
  files: {c.yaml: "initializer: {type: python, module: views_that_raise, path: '{dir}'}\n", views_that_raise.py: "def views(world):\n    raise ValueError('no views today')\n"}
  args: run {dir}/c.yaml --out {dir}/run --set termination.max_views=1
  exit: 2
  expect: ["python initializer: views_that_raise.views raised:", "Traceback (most recent call last):", "ValueError: no views today"]
  means: the Python function proposing the initial views raised; its traceback follows
  fix: fix the function (the traceback names the line); run it by hand with a world dict to debug
