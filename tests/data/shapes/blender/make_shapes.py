# Makes the Blender round-trip shapes of tests/assimp_blender_test.cpp: one model exported by
# Blender 3.4 as glTF (GLB), FBX (Blender's default Y up, and Z up with Y forward as 3ds Max
# writes) and OBJ. The model is Suzanne under a rotated, scaled and moved parent, so a lost node
# transform, axis or winding shows in the silhouette. Run from this folder:
#   blender -b --factory-startup --python make_shapes.py
# (about 3 s); the files are committed so the tests need no Blender.
import os
import bpy

here = os.path.dirname(os.path.abspath(__file__))
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.object.empty_add(location=(0.3, -0.2, 0.1))
parent = bpy.context.object
parent.rotation_euler = (0.4, 0.2, 0.7)
parent.scale = (1.5, 1.0, 0.8)
bpy.ops.mesh.primitive_monkey_add(size=1.0)
monkey = bpy.context.object
monkey.parent = parent
monkey.location = (0.2, 0.0, 0.5)
monkey.rotation_euler = (0.0, 0.3, 0.0)
bpy.ops.object.select_all(action='SELECT')

def out(name):
    return os.path.join(here, name)

bpy.ops.export_scene.gltf(filepath=out("monkey.glb"), export_format='GLB', export_materials='NONE')
bpy.ops.export_scene.fbx(filepath=out("monkey.fbx"), object_types={'EMPTY', 'MESH'})
bpy.ops.export_scene.fbx(filepath=out("monkey_zup.fbx"), object_types={'EMPTY', 'MESH'}, axis_up='Z', axis_forward='Y')
bpy.ops.wm.obj_export(filepath=out("monkey.obj"), export_materials=False)
