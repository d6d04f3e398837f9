"""Renders scenes/cornell-box.toml with Blender's Cycles, for bench/versus_cycles.py.

    blender -b --factory-startup -t 2 -P bench/cycles/cornell_box.py -- \
        --output out.exr [--size 512] [--spp 64] [--seed 0] [--threads 2] [--max-bounces 8] \
        [--min-light-bounces 2] [--png out.png]

It builds the scene that senca's loader makes of the toml (checked by versus_cycles.py, which
compares the two renderers' references):

- the geometry: scenes/assets/cornell-box.obj as it is (+y up; imported without the
  importer's axis conversion), its millimetres as metres (METRES_PER_MM below says why),
  each quad split into two triangles along its shorter diagonal, as senca's OBJ loader
  splits it (the walls are not quite planar, so the split moves their shading a little);
- the materials from the MTL's own numbers, read here: Kd as a Diffuse BSDF (Lambert,
  roughness 0), and where the MTL has Ke, an Emission shader of colour Ke and strength 1
  added to it, on the front side only (senca's emitters emit on the side their face's
  winding faces; Cycles' emission shader emits on both sides, so the back side keeps the
  diffuse part alone);
- the camera: the toml's position (in metres too), look_at and up, and its vertical fov
  (39.3077 degrees), sensor fit vertical, square pixels; clipping far beyond the box
  (senca's path tracer ignores near and far);
- the world black; film not transparent (background 0 in every pixel that sees nothing);
- the integrator as senca's path tracer by default: at most 8 bounces of every kind
  (diffuse, glossy, transmission, transparent; volumes 0): Cycles' max bounces N and senca's
  --max-depth N both gather direct light at the first N + 1 surfaces (measured: Cycles at
  N + 1 is 6 % brighter than senca at N = 1, at N the two agree); Russian roulette from the
  same surface as senca's (min light bounces 2: senca's roulette decides after the third
  surface whether a path goes on to the fourth, Cycles' decides on arriving at a surface
  past the min); no clamping, no light threshold (every
  light sample traces its shadow ray, as senca's do), no caustics filter, no adaptive
  sampling, no denoising, a box pixel filter 1 pixel wide (senca's default: samples uniform
  over the pixel). Cycles keeps its own sampling pattern (progressive multi-jitter, its
  default) and its own roulette probability (min(1, sqrt(max throughput)), where senca's is
  min(0.95, max throughput)).

It prints one line `versus_cycles: {json}` with render_s, the time of bpy.ops.render.render()
(Cycles' scene sync with its Embree BVH build, the path tracing, the render result; not
Blender's start-up, the OBJ import or writing the file) and render_cpu_s, the process's CPU
seconds over the same call; versus_cycles.py also reads Blender's own "Time:" line.
"""
import argparse
import json
import math
import os
import sys
import time
import tomllib

import bmesh
import bpy
from mathutils import Matrix, Vector

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENE = os.path.join(ROOT, "scenes", "cornell-box.toml")
OBJ = os.path.join(ROOT, "scenes", "assets", "cornell-box.obj")
MTL = os.path.join(ROOT, "scenes", "assets", "cornell-box.mtl")
# The OBJ's and the toml's millimetres become Blender's metres. Every quantity of the render
# should be the same at any scale, but Cycles 3.4's direct light from the mesh light is not (it
# samples a point on an emissive triangle as a spherical triangle or by area, choosing by
# distances: the likely cause). In millimetres
# its direct light on the back wall falls 0.4 % (mid-wall) to 1.6 % (near the ceiling) short of
# Lambert's closed form; in metres it is within 0.01 % of it, as senca is within 0.05 %
# (`versus_cycles.py --only-direct-light-check`).
METRES_PER_MM = 0.001


def arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="cornell_box.py")
    p.add_argument("--output", required=True, help="the linear image, .exr (32-bit float, RGB)")
    p.add_argument("--png", help="also an 8-bit sRGB PNG (Standard view transform)")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--spp", type=int, default=64)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--max-bounces", type=int, default=8)
    p.add_argument("--min-light-bounces", type=int, default=2)
    p.add_argument("--sampling-pattern", default="PROGRESSIVE_MULTI_JITTER",
                   choices=["PROGRESSIVE_MULTI_JITTER", "SOBOL"])
    return p.parse_args(argv)


def read_mtl(path):
    """{material name: {"Kd": (r, g, b), "Ke": (r, g, b)}} of an MTL file's colour statements."""
    materials, current = {}, None
    with open(path) as f:
        for line in f:
            words = line.split("#", 1)[0].split()
            if not words:
                continue
            if words[0] == "newmtl":
                current = materials.setdefault(" ".join(words[1:]), {})
            elif current is not None and words[0] in ("Kd", "Ke"):
                current[words[0]] = tuple(float(v) for v in words[1:4])
    return materials


def clear_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    for collection in (bpy.data.meshes, bpy.data.materials, bpy.data.cameras, bpy.data.lights):
        for block in list(collection):
            collection.remove(block)


def split_quads_as_senca(mesh):
    """Triangles as senca's OBJ loader makes them: a quad (0, 1, 2, 3) along 0-2 where that
    diagonal is strictly shorter (squared lengths in float in senca; ties do not occur here),
    else along 1-3; triangles stay, larger polygons as fans from their first corner."""
    bm = bmesh.new()
    bm.from_mesh(mesh)
    for face in list(bm.faces):
        verts = list(face.verts)
        if len(verts) == 3:
            continue
        if len(verts) == 4:
            p = [v.co for v in verts]
            along_02 = (p[2] - p[0]).length_squared < (p[3] - p[1]).length_squared
            pair = (verts[0], verts[2]) if along_02 else (verts[1], verts[3])
            bmesh.utils.face_split(face, pair[0], pair[1])
        else:
            bmesh.ops.triangulate(bm, faces=[face], quad_method="FIXED", ngon_method="EAR_CLIP")
    bm.to_mesh(mesh)
    bm.free()


def make_material(name, kd, ke):
    mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (*kd, 1.0)
    diffuse.inputs["Roughness"].default_value = 0.0
    if ke is None or max(ke) <= 0:
        links.new(diffuse.outputs["BSDF"], out.inputs["Surface"])
        return mat
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (*ke, 1.0)
    emission.inputs["Strength"].default_value = 1.0
    front = nodes.new("ShaderNodeAddShader")
    links.new(diffuse.outputs["BSDF"], front.inputs[0])
    links.new(emission.outputs["Emission"], front.inputs[1])
    # Backfacing 1 on the back side: the mix's second input, the diffuse part alone.
    geometry = nodes.new("ShaderNodeNewGeometry")
    mix = nodes.new("ShaderNodeMixShader")
    links.new(geometry.outputs["Backfacing"], mix.inputs["Fac"])
    links.new(front.outputs["Shader"], mix.inputs[1])
    links.new(diffuse.outputs["BSDF"], mix.inputs[2])
    links.new(mix.outputs["Shader"], out.inputs["Surface"])
    return mat


def import_box():
    bpy.ops.import_scene.obj(filepath=OBJ, axis_forward="Y", axis_up="Z", use_split_objects=True,
                             use_split_groups=False, use_smooth_groups=False, use_edges=False,
                             use_image_search=False)
    mtl = read_mtl(MTL)
    made = {}
    for obj in bpy.context.scene.objects:
        if obj.type != "MESH":
            continue
        obj.matrix_world = Matrix.Identity(4)  # the importer's axis conversion is identity here; be sure
        split_quads_as_senca(obj.data)
        obj.data.transform(Matrix.Scale(METRES_PER_MM, 4))
        for poly in obj.data.polygons:
            poly.use_smooth = False
        for slot in obj.material_slots:
            name = slot.material.name.split(".")[0] if slot.material else None
            if name not in mtl:
                raise SystemExit("cornell_box.py: material %r of %s is not in %s" % (name, obj.name, MTL))
            if name not in made:
                made[name] = make_material("senca_" + name, mtl[name]["Kd"], mtl[name].get("Ke"))
            slot.material = made[name]
    if set(made) != set(mtl):
        raise SystemExit("cornell_box.py: the OBJ uses %s, the MTL has %s" % (sorted(made), sorted(mtl)))


def read_camera():
    """The toml's camera: position, look_at, up and fov_y (degrees)."""
    with open(SCENE, "rb") as f:
        scene = tomllib.load(f)
    camera = scene["camera"]
    if camera.get("projection", "perspective") != "perspective":
        raise SystemExit("cornell_box.py: expected a perspective camera given by position and look_at in " + SCENE)
    if [o["mesh"] for o in scene["object"]] != ["assets/cornell-box.obj"] or "light" in scene:
        raise SystemExit("cornell_box.py: %s is not the one-mesh scene this script rebuilds" % SCENE)
    return (Vector(camera["position"]), Vector(camera["look_at"]), Vector(camera.get("up", [0, 1, 0])),
            float(camera["fov_y"]))


def add_camera():
    position, look_at, up_hint, fov_y = read_camera()
    cam_data = bpy.data.cameras.new("camera")
    cam_data.type = "PERSP"
    cam_data.sensor_fit = "VERTICAL"
    cam_data.sensor_height = 25.0
    cam_data.lens = 12.5 / math.tan(math.radians(fov_y) / 2)  # angle_y = fov_y
    cam_data.clip_start = 0.001
    cam_data.clip_end = 1000.0
    cam_data.shift_x = cam_data.shift_y = 0.0
    cam = bpy.data.objects.new("camera", cam_data)
    bpy.context.scene.collection.objects.link(cam)
    # senca's frame (scene/camera.cpp): right = forward x up, up' = right x forward. Blender's
    # camera looks down its local -z with local +y up.
    forward = (look_at - position).normalized()
    right = forward.cross(up_hint).normalized()
    up = right.cross(forward)
    m = Matrix.Identity(4)
    for row in range(3):
        m[row][0], m[row][1], m[row][2], m[row][3] = right[row], up[row], -forward[row], position[row] * METRES_PER_MM
    cam.matrix_world = m
    bpy.context.scene.camera = cam
    return cam


def configure(args):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.render.resolution_x = scene.render.resolution_y = args.size
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0
    scene.render.threads_mode = "FIXED"
    scene.render.threads = args.threads
    scene.render.film_transparent = False
    scene.render.use_persistent_data = False
    scene.render.use_compositing = False
    scene.render.use_sequencer = False
    scene.render.use_motion_blur = False
    c = scene.cycles
    c.device = "CPU"
    c.samples = args.spp
    c.use_adaptive_sampling = False
    c.time_limit = 0.0
    c.use_denoising = False
    c.seed = args.seed
    c.use_animated_seed = False
    c.sampling_pattern = args.sampling_pattern
    c.sample_offset = 0
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    c.max_bounces = args.max_bounces
    c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = args.max_bounces
    c.transparent_max_bounces = args.max_bounces
    c.volume_bounces = 0
    c.min_light_bounces = args.min_light_bounces
    c.min_transparent_bounces = 0
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.light_sampling_threshold = 0.0
    c.blur_glossy = 0.0
    c.caustics_reflective = c.caustics_refractive = True
    c.use_auto_tile = False
    for layer in scene.view_layers:
        layer.use_pass_combined = True
        layer.samples = 0
        layer.cycles.use_denoising = False
    # Scene-linear radiance in the EXR; the Standard view transform (the sRGB curve) for the PNG.
    scene.display_settings.display_device = "sRGB"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.view_settings.use_curve_mapping = False
    scene.sequencer_colorspace_settings.name = "Linear"
    world = bpy.data.worlds.get("World") or bpy.data.worlds.new("World")
    world.use_nodes = True
    background = world.node_tree.nodes.get("Background")
    background.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
    background.inputs["Strength"].default_value = 0.0
    scene.world = world


def save(path, file_format):
    settings = bpy.context.scene.render.image_settings
    settings.file_format = file_format
    settings.color_mode = "RGB"
    if file_format == "OPEN_EXR":
        settings.color_depth = "32"
        settings.exr_codec = "ZIP"
        settings.use_preview = False
    else:
        settings.color_depth = "8"
        settings.compression = 15
    bpy.data.images["Render Result"].save_render(filepath=path)


def main():
    args = arguments()
    clear_scene()
    import_box()
    add_camera()
    configure(args)
    start, cpu_start = time.perf_counter(), time.process_time()
    bpy.ops.render.render()
    render_s, render_cpu_s = time.perf_counter() - start, time.process_time() - cpu_start
    start = time.perf_counter()
    save(os.path.abspath(args.output), "OPEN_EXR")
    save_s = time.perf_counter() - start
    if args.png:
        save(os.path.abspath(args.png), "PNG")
    triangles = sum(len(o.data.polygons) for o in bpy.context.scene.objects if o.type == "MESH")
    report = {"render_s": render_s, "render_cpu_s": render_cpu_s, "save_s": save_s, "triangles": triangles,
              "blender": bpy.app.version_string, "spp": args.spp, "seed": args.seed,
              "threads": bpy.context.scene.render.threads}
    print("versus_cycles: " + json.dumps(report))
    sys.stdout.flush()


main()
