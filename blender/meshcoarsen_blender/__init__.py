"""meshcoarsen in Blender: "Coarsen to n vertices", an operator on the active
mesh object (bpy.ops.object.coarsen), in the Object menu and the Mesh menu of
Edit Mode. The mesh (its faces as triangles, in the object's own
coordinates) is coarsened by the meshcoarsen Python package to a uniform
mesh of exactly n vertices, which replaces the object's mesh (undoable) or,
with new_object, goes into a new object beside it that becomes the active
one. From the menus it runs beside Blender's own loop, its progress in the
progress indicator, Esc cancels; from Python (and in background mode) it
runs to the end before it returns. A request the library refuses (an n out
of range, a mesh without faces) is an ERROR report, with the library's
message. Needs the meshcoarsen package where Blender's Python imports it
(scripts/setup.sh installs it for Debian's python3, which Debian's
Blender uses)."""

import threading

import bpy
from bpy.props import BoolProperty, FloatProperty, IntProperty

bl_info = {
    "name": "meshcoarsen",
    "description": "Coarsen a mesh to exactly n vertices of uniform, near-equilateral triangles",
    "author": "meshcoarsen",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Object > Coarsen to n vertices (and Mesh in Edit Mode)",
    "category": "Mesh",
}


def _package():
    try:
        import meshcoarsen
    except ImportError as e:
        raise RuntimeError("the meshcoarsen Python package is not installed where Blender's Python "
                           "finds it (scripts/setup.sh installs it): %s" % e)
    return meshcoarsen


def _triangles(obj):
    """The object's mesh as arrays: vertices (N, 3) float64 in its own
    coordinates, and its faces as triangles (M, 3) int32."""
    import numpy as np

    mesh = obj.data
    vertices = np.empty(3 * len(mesh.vertices), dtype=np.float64)
    mesh.vertices.foreach_get("co", vertices)
    mesh.calc_loop_triangles()
    faces = np.empty(3 * len(mesh.loop_triangles), dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", faces)
    return vertices.reshape(-1, 3), faces.reshape(-1, 3)


def _mesh(name, vertices, faces):
    """A new mesh datablock of these triangles."""
    import numpy as np

    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", vertices.astype(np.float32).ravel())
    mesh.loops.add(3 * len(faces))
    mesh.loops.foreach_set("vertex_index", faces.astype(np.int32).ravel())
    mesh.polygons.add(len(faces))
    mesh.polygons.foreach_set("loop_start", np.arange(0, 3 * len(faces), 3, dtype=np.int32))
    mesh.polygons.foreach_set("loop_total", np.full(len(faces), 3, dtype=np.int32))
    mesh.update(calc_edges=True)
    mesh.validate()
    return mesh


class _Cancelled(Exception):
    pass


class OBJECT_OT_coarsen(bpy.types.Operator):
    """Coarsen the active mesh to exactly n vertices of uniform, near-equilateral triangles"""

    bl_idname = "object.coarsen"
    bl_label = "Coarsen to n vertices"
    bl_options = {"REGISTER", "UNDO"}

    n: IntProperty(name="Vertices", description="The vertex count of the result (0: use Share)",
                   default=2000, min=0)
    share: FloatProperty(name="Share", description="With Vertices 0: the share of the input's vertices",
                         default=0.1, min=0.0, max=1.0, subtype="FACTOR")
    adapt: FloatProperty(name="Adapt", description="Denser where curved: the densest up to this many "
                         "times the sparsest (1: uniform)", default=1.0, min=1.0, max=10.0)
    sharp: FloatProperty(name="Sharp angle", description="Edges bent more than this many degrees are "
                         "kept as creases (0: none)", default=40.0, min=0.0, max=180.0)
    min_handle: FloatProperty(name="Smallest handle", description="Handles and holes narrower than this "
                              "many cluster diameters are cut (0: keep all)", default=1.0, min=0.0,
                              max=100.0)
    seed: IntProperty(name="Seed", description="The same seed gives the same result", default=0, min=0)
    new_object: BoolProperty(name="New object", description="Put the result into a new object (the "
                             "active one then) instead of replacing the mesh", default=False)

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def _request(self):
        n = self.n if self.n > 0 else float(self.share)
        options = {"adapt": self.adapt, "sharp": self.sharp, "min_handle": self.min_handle,
                   "seed": self.seed}
        return n, options

    def _begin(self, context):
        """The input, or None after an ERROR report."""
        obj = context.active_object
        if obj.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        try:
            self._mc = _package()
        except RuntimeError as e:
            self.report({"ERROR"}, str(e))
            return None
        vertices, faces = _triangles(obj)
        if self.n == 0 and not self.share > 0:
            self.report({"ERROR"}, "coarsen: give Vertices, or a Share above 0")
            return None
        return obj, vertices, faces

    def _finish(self, context, obj, result):
        vertices, faces, _ = result
        mesh = _mesh(obj.data.name + " coarse", vertices, faces)
        if self.new_object:
            made = bpy.data.objects.new(obj.name + " coarse", mesh)
            made.matrix_world = obj.matrix_world
            for collection in obj.users_collection:
                collection.objects.link(made)
            obj.select_set(False)
            made.select_set(True)
            context.view_layer.objects.active = made
        else:
            obj.data = mesh
        self.report({"INFO"}, "coarsened to %d vertices, %d faces" % (len(vertices), len(faces)))
        return {"FINISHED"}

    def execute(self, context):
        """To the end before it returns (from Python, background mode, redo)."""
        begun = self._begin(context)
        if begun is None:
            return {"CANCELLED"}
        obj, vertices, faces = begun
        n, options = self._request()
        wm = context.window_manager
        wm.progress_begin(0, 100)
        try:
            result = self._mc.coarsen(vertices, faces, n, progress=lambda stage, done:
                                      wm.progress_update(100 * done), **options)
        except Exception as e:  # a refused request, out of memory, the library's own error
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        finally:
            wm.progress_end()
        return self._finish(context, obj, result)

    def invoke(self, context, event):
        """From the menus: the run beside Blender's loop, Esc cancels."""
        if context.window is None or bpy.app.background:  # no event loop to follow it
            return self.execute(context)
        begun = self._begin(context)
        if begun is None:
            return {"CANCELLED"}
        self._obj, vertices, faces = begun
        n, options = self._request()
        self._done, self._cancel, self._outcome = [0.0], threading.Event(), {}

        def progress(stage, done):
            self._done[0] = done
            if self._cancel.is_set():
                raise _Cancelled()

        def run():
            try:
                self._outcome["result"] = self._mc.coarsen(vertices, faces, n, progress=progress,
                                                           **options)
            except BaseException as e:  # handed to the modal step
                self._outcome["error"] = e

        self._thread = threading.Thread(target=run, name="meshcoarsen", daemon=True)
        self._thread.start()
        wm = context.window_manager
        wm.progress_begin(0, 100)
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        wm = context.window_manager
        if event.type == "ESC":
            self._cancel.set()
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}  # Blender goes on meanwhile
        wm.progress_update(100 * self._done[0])
        if self._thread.is_alive():
            return {"RUNNING_MODAL"}
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        error = self._outcome.get("error")
        if isinstance(error, _Cancelled):
            self.report({"WARNING"}, "coarsen: cancelled")
            return {"CANCELLED"}
        if error is not None:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        try:
            self._obj.name
        except ReferenceError:
            self.report({"ERROR"}, "coarsen: the object was deleted during the run")
            return {"CANCELLED"}
        return self._finish(context, self._obj, self._outcome["result"])


def _menu(self, context):
    self.layout.separator()
    self.layout.operator(OBJECT_OT_coarsen.bl_idname)


def register():
    bpy.utils.register_class(OBJECT_OT_coarsen)
    bpy.types.VIEW3D_MT_object.append(_menu)
    bpy.types.VIEW3D_MT_edit_mesh.append(_menu)


def unregister():
    bpy.types.VIEW3D_MT_edit_mesh.remove(_menu)
    bpy.types.VIEW3D_MT_object.remove(_menu)
    bpy.utils.unregister_class(OBJECT_OT_coarsen)
