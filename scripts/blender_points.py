"""Blender's Geometry Nodes route for a lightplan point-cloud sequence (docs/export-format.md).

    lightplan export run.h5 config.json --frames 300 -o scene.glb --points pts/leaves
    blender --background --python scripts/blender_points.py -- \
        --scene scene.glb --points pts/leaves [--start-number 1] [--save leaves.blend]

(or, in a running Blender: Scripting workspace, open this file, set ARGS below, Run Script).

What it builds:
  - the unit meshes of the shapes, taken from the exported scene (meshes "shape<S>_colour<C>";
    the scene's instance objects are removed, its camera kept: it is the render's view), as
    objects "lightplan_shape_<S>" in the collection "lightplan_shapes", hidden, each with the
    material "lightplan_Cd" (an Attribute node of type Instancer reading Cd);
  - the object "lightplan_points": one vertex per instance with the CSV's attributes id (int),
    shape (int), pscale (float), Cd (colour) and orient as rotation (an Euler XYZ vector, since
    Geometry Nodes in 3.4 take Euler angles), in Blender's Z-up frame: glTF (x, y, z) is Blender
    (x, -z, y), and the quaternion (x, y, z, w) is Blender's (w, x, -z, y);
  - on it, a Geometry Nodes modifier: Instance on Points with Pick Instance from the collection
    (Instance Index = shape, Rotation = rotation, Scale = pscale); point attributes pass to the
    instances, so the material sees Cd;
  - a frame-change handler that loads PREFIX.%04d.csv for the current frame (scene frame
    frame_start + k shows file start_number + k; beyond the last file the last one is shown).
    A saved .blend keeps the loader as the text block "lightplan_points_loader.py", registered
    to run when the file opens (Blender asks to allow scripts: Auto Run Python Scripts).
Set the scene's fps to the export's before playing, as for the glTF import.
"""
import os
import sys

import bpy

LOADER = r'''
import csv
import os

import bpy
from mathutils import Quaternion

def lightplan_points_path(prefix, number):
    return "%s.%04d.csv" % (prefix, number)

def lightplan_points_load(obj, frame):
    prefix = bpy.path.abspath(obj["lightplan_points_prefix"])
    first, count = obj["lightplan_points_start"], obj["lightplan_points_frames"]
    k = min(max(frame - bpy.context.scene.frame_start, 0), count - 1)
    with open(lightplan_points_path(prefix, first + k), newline="") as f:
        rows = list(csv.reader(f))
    head, rows = rows[0], rows[1:]
    col = {name: i for i, name in enumerate(head)}
    mesh = obj.data
    if len(mesh.vertices) != len(rows):
        mesh.clear_geometry()
        mesh.vertices.add(len(rows))
    co, rot, ids, shapes, scales, colours = [], [], [], [], [], []
    for r in rows:
        x, y, z = (float(r[col[c]]) for c in ("P[x]", "P[y]", "P[z]"))
        co += [x, -z, y]
        qx, qy, qz, qw = (float(r[col[c]]) for c in ("orient[x]", "orient[y]", "orient[z]", "orient[w]"))
        rot += list(Quaternion((qw, qx, -qz, qy)).to_euler("XYZ"))
        ids.append(int(r[col["id"]]))
        shapes.append(int(r[col["shape"]]))
        scales.append(float(r[col["pscale"]]))
        colours += [float(r[col["Cd[r]"]]), float(r[col["Cd[g]"]]), float(r[col["Cd[b]"]]), 1.0]
    mesh.vertices.foreach_set("co", co)
    for name, kind, values, field in (("id", "INT", ids, "value"), ("shape", "INT", shapes, "value"),
                                      ("pscale", "FLOAT", scales, "value"), ("rotation", "FLOAT_VECTOR", rot, "vector"),
                                      ("Cd", "FLOAT_COLOR", colours, "color")):
        a = mesh.attributes.get(name) or mesh.attributes.new(name, kind, "POINT")
        a.data.foreach_set(field, values)
    mesh.update()

@bpy.app.handlers.persistent
def lightplan_points_frame(scene, *args):
    for obj in scene.objects:
        if "lightplan_points_prefix" in obj:
            lightplan_points_load(obj, scene.frame_current)

def lightplan_points_register():
    handlers = bpy.app.handlers.frame_change_pre
    for h in [h for h in handlers if getattr(h, "__name__", "") == "lightplan_points_frame"]:
        handlers.remove(h)
    handlers.append(lightplan_points_frame)

lightplan_points_register()
'''

ARGS = []  # when run from Blender's text editor: e.g. ["--scene", "/path/scene.glb", "--points", "/path/pts/leaves"]


def parse(argv):
    opts = {"--start-number": "1", "--save": ""}
    it = iter(argv)
    for a in it:
        if a not in ("--scene", "--points", "--start-number", "--save"):
            raise SystemExit("blender_points.py: unknown argument %r (expected --scene, --points, --start-number, --save)" % a)
        opts[a] = next(it, None)
        if opts[a] is None:
            raise SystemExit("blender_points.py: %s needs a value" % a)
    for need in ("--scene", "--points"):
        if need not in opts:
            raise SystemExit("blender_points.py: missing %s" % need)
    return opts


def shape_objects(scene_path):
    """Imports the exported scene and keeps one unit mesh per shape, as hidden objects."""
    before = set(bpy.data.objects)
    bpy.ops.import_scene.gltf(filepath=scene_path, import_shading="FLAT")
    imported = [o for o in bpy.data.objects if o not in before]
    meshes = {}
    for mesh in bpy.data.meshes:
        if mesh.name.startswith("shape") and "_colour" in mesh.name:
            s = int(mesh.name[5:mesh.name.index("_colour")])
            meshes.setdefault(s, mesh)
    collection = bpy.data.collections.new("lightplan_shapes")
    bpy.context.scene.collection.children.link(collection)
    material = bpy.data.materials.new("lightplan_Cd")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    attribute = nodes.new("ShaderNodeAttribute")
    attribute.attribute_type, attribute.attribute_name = "INSTANCER", "Cd"
    material.node_tree.links.new(attribute.outputs["Color"], nodes["Principled BSDF"].inputs["Base Color"])
    # Every shape index up to the largest gets an object, so Pick Instance's index is the shape's;
    # a shape no instance uses is one loose vertex (Collection Info skips empty geometry).
    for s in range(max(meshes) + 1 if meshes else 0):
        if s in meshes:
            mesh = meshes[s].copy()
        else:
            mesh = bpy.data.meshes.new("lightplan_unused_%04d" % s)
            mesh.from_pydata([(0.0, 0.0, 0.0)], [], [])
        mesh.materials.clear()
        mesh.materials.append(material)
        obj = bpy.data.objects.new("lightplan_shape_%04d" % s, mesh)
        collection.objects.link(obj)
    for o in imported:
        if o.type != "CAMERA":
            bpy.data.objects.remove(o, do_unlink=True)
    bpy.context.view_layer.layer_collection.children[collection.name].exclude = True
    return collection


def instance_nodes(collection):
    group = bpy.data.node_groups.new("lightplan_instances", "GeometryNodeTree")
    group.inputs.new("NodeSocketGeometry", "Geometry")
    group.outputs.new("NodeSocketGeometry", "Geometry")
    n, link = group.nodes, group.links.new
    source, sink = n.new("NodeGroupInput"), n.new("NodeGroupOutput")
    shapes = n.new("GeometryNodeCollectionInfo")
    shapes.inputs["Collection"].default_value = collection
    shapes.inputs["Separate Children"].default_value = True
    shapes.inputs["Reset Children"].default_value = True
    place = n.new("GeometryNodeInstanceOnPoints")
    place.inputs["Pick Instance"].default_value = True

    def attribute(name, kind):
        a = n.new("GeometryNodeInputNamedAttribute")
        a.data_type = kind
        a.inputs["Name"].default_value = name
        # One output per type, all named "Attribute": the enabled one is the data type's.
        return next(o for o in a.outputs if o.enabled)

    link(source.outputs[0], place.inputs["Points"])
    link(shapes.outputs[0], place.inputs["Instance"])
    link(attribute("shape", "INT"), place.inputs["Instance Index"])
    link(attribute("rotation", "FLOAT_VECTOR"), place.inputs["Rotation"])
    link(attribute("pscale", "FLOAT"), place.inputs["Scale"])
    link(place.outputs[0], sink.inputs[0])
    return group


def main(argv):
    opts = parse(argv)
    prefix = os.path.abspath(opts["--points"])
    start = int(opts["--start-number"])
    frames = 0
    while os.path.exists("%s.%04d.csv" % (prefix, start + frames)):
        frames += 1
    if frames == 0:
        raise SystemExit("blender_points.py: --points: no %s.%04d.csv" % (prefix, start))
    collection = shape_objects(os.path.abspath(opts["--scene"]))
    mesh = bpy.data.meshes.new("lightplan_points")
    obj = bpy.data.objects.new("lightplan_points", mesh)
    bpy.context.scene.collection.objects.link(obj)
    obj["lightplan_points_prefix"], obj["lightplan_points_start"], obj["lightplan_points_frames"] = prefix, start, frames
    obj.modifiers.new("lightplan_instances", "NODES").node_group = instance_nodes(collection)
    text = bpy.data.texts.get("lightplan_points_loader.py") or bpy.data.texts.new("lightplan_points_loader.py")
    text.from_string(LOADER)
    text.use_module = True  # runs when a saved .blend opens (if scripts may run)
    exec(compile(LOADER, "lightplan_points_loader.py", "exec"), {"__name__": "lightplan_points_loader"})
    scene = bpy.context.scene
    scene.frame_end = scene.frame_start + frames - 1
    scene.frame_set(scene.frame_start)
    if opts["--save"]:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(opts["--save"]))
    print("lightplan_points: %d frames from %s.%04d.csv, %d instances" % (frames, prefix, start, len(mesh.vertices)))


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else ARGS)
