"""The Blender add-on (blender/meshcoarsen_blender) in Debian's Blender, in
background mode: installed from a zip of the repository's folder and
enabled as a user does; an ico sphere coarsened to exactly n vertices
(manifold triangles), undo giving the sphere back, new_object leaving it
and making a new active object, and an n out of range CANCELLED with the
library's message as an ERROR report (tests/blender_test.sh reads it).

    blender -b --factory-startup --python tests/blender_test.py -- REPOSITORY"""

import os
import sys
import tempfile
import zipfile

import bmesh
import bpy

repository = sys.argv[sys.argv.index("--") + 1]
failed = []


def check(name, ok):
    print(("ok " if ok else "FAIL ") + name, flush=True)
    if not ok:
        failed.append(name)


def manifold_triangles(obj):
    m = bmesh.new()
    m.from_mesh(obj.data)
    ok = all(len(f.verts) == 3 for f in m.faces) and all(e.is_manifold for e in m.edges)
    m.free()
    return ok


with tempfile.TemporaryDirectory() as tmp:
    archive = os.path.join(tmp, "meshcoarsen_blender.zip")
    folder = os.path.join(repository, "blender", "meshcoarsen_blender")
    with zipfile.ZipFile(archive, "w") as z:
        for name in sorted(os.listdir(folder)):
            if name.endswith(".py"):
                z.write(os.path.join(folder, name), os.path.join("meshcoarsen_blender", name))
    bpy.ops.preferences.addon_install(filepath=archive)
    bpy.ops.preferences.addon_enable(module="meshcoarsen_blender")
check("the add-on installs and enables", hasattr(bpy.ops.object, "coarsen"))
import meshcoarsen  # noqa: E402  (where Blender's Python found it)

print("package", meshcoarsen.__file__, meshcoarsen.__version__, flush=True)

bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=5, radius=1.0)
name = bpy.context.active_object.name
before = len(bpy.data.objects[name].data.vertices)
bpy.ops.ed.undo_push(message="the sphere")
sphere = bpy.data.objects[name]

result = bpy.ops.object.coarsen(n=500)
check("coarsen(n=500): FINISHED, exactly 500 vertices, manifold triangles",
      result == {"FINISHED"} and len(sphere.data.vertices) == 500 and manifold_triangles(sphere))

# the step Blender's interface pushes after an operator marked UNDO (a
# script in background mode pushes its own), then Ctrl-Z
bpy.ops.ed.undo_push(message="Coarsen to n vertices")
window = bpy.context.window_manager.windows[0]  # background mode has the startup file's
with bpy.context.temp_override(window=window, screen=window.screen, area=window.screen.areas[0]):
    bpy.ops.ed.undo()
sphere = bpy.data.objects[name]
check("undo gives the sphere back (%d vertices)" % before, len(sphere.data.vertices) == before)

bpy.context.view_layer.objects.active = sphere
result = bpy.ops.object.coarsen(n=300, new_object=True, seed=2, sharp=0)
made = bpy.context.active_object
check("new_object: a new active object of 300 vertices, the sphere kept",
      result == {"FINISHED"} and made != sphere and len(made.data.vertices) == 300
      and len(sphere.data.vertices) == before and manifold_triangles(made))

bpy.context.view_layer.objects.active = sphere
result = bpy.ops.object.coarsen("INVOKE_DEFAULT", n=0, share=0.05)  # as from the menu
check("share=0.05 with n=0, invoked: 5% of the vertices", result == {"FINISHED"}
      and len(sphere.data.vertices) == round(0.05 * before))

count = len(sphere.data.vertices)
try:
    result = bpy.ops.object.coarsen(n=10 ** 8)
except RuntimeError as e:  # Blender raises the ERROR report from a Python call
    print("reported:", e, flush=True)
    result = {"CANCELLED"}
check("n out of range: CANCELLED, the mesh as it was", result == {"CANCELLED"}
      and len(sphere.data.vertices) == count)

print("%d failed" % len(failed), flush=True)
sys.exit(1 if failed else 0)
