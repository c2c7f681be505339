#!/usr/bin/env bash
# Makes a 100,000-triangle UV sphere (250 segments x 201 rings) with Blender (headless, ~5 s) as
# GLB, FBX and OBJ, twice: as Blender exports by default (normals and UVs; glTF splits the
# flat-shaded vertices, 10.8 MB) and with positions only in the GLB and OBJ (Blender's FBX always
# holds normals and UVs, deflated), then runs bench_shapes once per file, so each one's peak memory
# is its own (benchmarks/RESULTS.md, "Shapes through assimp").
# Usage: bash benchmarks/bench_shapes.sh [BUILD_TREE] (default build/release).
set -euo pipefail
cd "$(dirname "$0")/.."
tree=${1:-build/release}
out=out/bench-shapes
mkdir -p "$out/default" "$out/positions"
if [ ! -f "$out/positions/sphere100k.obj" ]; then
  blender -b --factory-startup --python-expr "
import bpy
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.mesh.primitive_uv_sphere_add(segments=250, ring_count=201)
bpy.ops.object.modifier_add(type='TRIANGULATE')
bpy.ops.object.modifier_apply(modifier='Triangulate')
for kind in ('default', 'positions'):
    d = '$PWD/$out/' + kind + '/sphere100k'
    lean = kind == 'positions'
    bpy.ops.export_scene.gltf(filepath=d + '.glb', export_format='GLB', export_materials='NONE',
                              export_normals=not lean, export_texcoords=not lean)
    bpy.ops.export_scene.fbx(filepath=d + '.fbx', object_types={'MESH'})
    bpy.ops.wm.obj_export(filepath=d + '.obj', export_materials=False, export_normals=not lean, export_uv=not lean)
" > "$out/blender.log" 2>&1
fi
uptime
for kind in default positions; do
  ls -l "$out/$kind"/sphere100k.*
  for f in glb fbx obj; do
    LIGHTPLAN_BENCH_SHAPES=$out/$kind "$tree/benchmarks/bench_shapes" --benchmark_filter="BM_LoadShape_$f/" | grep BM_
  done
done
uptime
