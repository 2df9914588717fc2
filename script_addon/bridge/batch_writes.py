"""The second and third transform property of many objects in one ``foreach_set``.

An RNA write of an object property (``obj.rotation_euler = ...``) parses its
value, stores it and runs the property's update, which tags the object for the
depsgraph and queues a notifier: inside a frame change the first write of an
object costs about 1.5 µs, every further one about 0.9 µs. ``foreach_set``
stores the values of a whole collection in one call and runs no update of its
items. So the Mirror (bridge/mirror.py) writes the first changed property of
an object through RNA, which tags it (Blender then evaluates the object's
whole transform from the stored values, all of them), and queues the object's
other changed properties here; :meth:`WriteBatch.flush` writes each queued
property with one ``foreach_get`` and one ``foreach_set`` over
``bpy.data.objects`` (the values of the objects not queued are read and
written back unchanged), or, for a few objects in a big file, through RNA.

``bpy.data.objects``, not the program's collection: a ``foreach_set`` over a
``Collection.objects`` runs that collection's update, and Blender's next
evaluation then costs more (measured: about 1.2 ms a frame with 1,000
objects) than the writes it saves.

Where an object stands in ``bpy.data.objects`` is found by its
``session_uid``; the ``session_uid`` of every object is read (one
``foreach_get``) at every flush, so objects added, removed or renamed (the
order is by name) since the last flush are seen. Should a ``foreach_*`` call
fail (another Blender), the batch says so once and writes through RNA from
then on: never an error into the frame change.
"""

from __future__ import annotations

from array import array

import bpy

# the ID property that names a data-block for the whole session (without it
# every write goes through RNA)
HAS_UID = "session_uid" in bpy.types.ID.bl_rna.properties

# below one queued object in MIN_SHARE objects of the file, a foreach_get +
# foreach_set of every object costs more than the RNA writes it saves
# (measured: about 0.05 µs an object, against about 0.9 µs a write)
MIN_SHARE = 16


class WriteBatch:
    """Where the objects stand in ``bpy.data.objects`` (kept from one flush
    to the next), and the writes of one sync at a time."""

    def __init__(self):
        self._uids = None            # session_uid of every object, at the last flush
        self._index = {}             # session_uid -> index in bpy.data.objects
        self._slots = {}             # object -> index, for the objects written before
        self.batched = 0             # writes done by foreach_set so far (tests, benchmarks)
        self.off = not HAS_UID       # every write through RNA (also after a failed batch)

    def flush(self, queued):
        """Write ``queued``, a dict property -> ``[(object, values, owner)]``
        (``obj.<prop> = values``, 3 floats each); returns the owners of the
        objects that are gone (ReferenceError)."""
        objects = bpy.data.objects
        n = len(objects)
        lost = []
        for prop, items in queued.items():
            if not items:
                continue
            if not self.off and len(items) * MIN_SHARE >= n:
                try:
                    items = self._write_all(objects, n, prop, items)
                except (TypeError, ValueError, RuntimeError, AttributeError) as e:
                    # a Blender whose foreach_* refuses this: RNA writes from now on
                    self.off = True
                    print(f"Script: writing {prop} through RNA ({type(e).__name__}: {e})")
            for obj, values, owner in items:
                try:
                    setattr(obj, prop, values)
                except ReferenceError:
                    lost.append(owner)
        return lost

    def _write_all(self, objects, n, prop, items):
        """One foreach_set of ``prop`` over every object; returns the items
        it could not place (for RNA writes)."""
        uids = array("i", bytes(4 * n))
        objects.foreach_get("session_uid", uids)
        if uids != self._uids:
            self._uids = uids
            self._index = {u: i for i, u in enumerate(uids)}
            self._slots = {}
        slots = self._slots
        buf = array("f", bytes(12 * n))
        objects.foreach_get(prop, buf)
        rest = []
        for item in items:
            obj = item[0]
            i = slots.get(obj)
            if i is None:
                try:
                    i = self._index.get(obj.session_uid)
                except ReferenceError:
                    i = None
                if i is None:
                    rest.append(item)
                    continue
                slots[obj] = i
            i *= 3
            buf[i], buf[i + 1], buf[i + 2] = item[1]
        objects.foreach_set(prop, buf)
        self.batched += len(items) - len(rest)
        return rest
