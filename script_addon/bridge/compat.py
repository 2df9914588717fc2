"""The one compatibility layer for Blender's Action API.

Blender 4.2 LTS keeps F-curves in ``action.fcurves``. Blender 4.4 added
slotted actions (an action has slots; an ID animates through one slot; its
F-curves live in a channelbag of a keyframe strip) and 5.0 removed
``action.fcurves``. Everything in the bridge that reads or writes F-curves goes
through these few functions, so the rest works on either API.
"""

from __future__ import annotations

import bpy

SLOTTED = "slots" in bpy.types.Action.bl_rna.properties


def _channelbag(action, slot, create):
    if not action.layers:
        if not create:
            return None
        action.layers.new("Layer")
    layer = action.layers[0]
    if not layer.strips:
        if not create:
            return None
        layer.strips.new(type="KEYFRAME")
    strip = layer.strips[0]
    bag = strip.channelbag(slot, ensure=create)
    return bag


def ensure_action(id_data, name):
    """The action animating ``id_data``, created (and assigned) if needed."""
    ad = id_data.animation_data or id_data.animation_data_create()
    action = ad.action
    if action is None:
        action = bpy.data.actions.new(name)
        ad.action = action
    if SLOTTED and ad.action_slot is None:
        slot = None
        for s in action.slots:
            if s.target_id_type == id_data.id_type:
                slot = s
                break
        if slot is None:
            slot = action.slots.new(id_type=id_data.id_type, name=id_data.name)
        ad.action_slot = slot
    return action


def fcurves(id_data, create=False):
    """The F-curve collection animating ``id_data`` (None if it has none)."""
    ad = id_data.animation_data
    if ad is None or ad.action is None:
        if not create:
            return None
        ensure_action(id_data, id_data.name)
        ad = id_data.animation_data
    action = ad.action
    if not SLOTTED:
        return action.fcurves
    if ad.action_slot is None:
        if not create:
            return None
        ensure_action(id_data, action.name)
    bag = _channelbag(action, ad.action_slot, create)
    return None if bag is None else bag.fcurves


def find_fcurve(id_data, data_path, index=0):
    curves = fcurves(id_data)
    if curves is None:
        return None
    return curves.find(data_path, index=index)


def new_fcurve(id_data, data_path, index=0, group=""):
    """A new (or the existing) F-curve of ``id_data`` for ``data_path[index]``."""
    curves = fcurves(id_data, create=True)
    fc = curves.find(data_path, index=index)
    if fc is None:
        if SLOTTED:
            fc = curves.new(data_path, index=index)
            if group:
                # groups belong to the channelbag, not to its F-curve collection
                ad = id_data.animation_data
                bag = _channelbag(ad.action, ad.action_slot, False)
                grp = bag.groups.get(group) if bag is not None else None
                if grp is None and bag is not None:
                    grp = bag.groups.new(group)
                if grp is not None:
                    fc.group = grp
        else:
            fc = curves.new(data_path, index=index, action_group=group)
    return fc


#: whether a channel bag's ``fcurves.new`` takes the group (Blender 5.0)
_NEW_TAKES_GROUP = SLOTTED and "group_name" in \
    bpy.types.ActionChannelbagFCurves.bl_rna.functions["new"].parameters


class CurveWriter:
    """The F-curves of one ID made in one go: the F-curve collection (and on
    slotted actions the channel bag, which owns the groups) is looked up
    once, not per curve (the bake writes hundreds), and while the ID had no
    F-curve before (``fresh``) only the curves made here are looked for."""

    def __init__(self, id_data):
        curves = fcurves(id_data)
        self.fresh = curves is None or len(curves) == 0
        self._made = set()         # (data_path, index) of the curves made here
        self.curves = curves if curves is not None else fcurves(id_data, create=True)
        self._bag = None
        self._groups = {}
        if SLOTTED and not _NEW_TAKES_GROUP:
            ad = id_data.animation_data
            self._bag = _channelbag(ad.action, ad.action_slot, False)

    def curve(self, data_path, index=0, group=""):
        """A new (or the existing) F-curve for ``data_path[index]``."""
        curves = self.curves
        key = (data_path, index)
        if not self.fresh or key in self._made:
            fc = curves.find(data_path, index=index)
            if fc is not None:
                return fc
        self._made.add(key)
        if not SLOTTED:
            return curves.new(data_path, index=index, action_group=group)
        if _NEW_TAKES_GROUP:
            return curves.new(data_path, index=index, group_name=group)
        fc = curves.new(data_path, index=index)
        bag = self._bag
        if group and bag is not None:
            grp = self._groups.get(group)
            if grp is None:
                grp = bag.groups.get(group) or bag.groups.new(group)
                self._groups[group] = grp
            fc.group = grp
        return fc

    def drop(self, data_path, index=0):
        """Remove the F-curve for ``data_path[index]``, if there is one."""
        if self.fresh and (data_path, index) not in self._made:
            return
        fc = self.curves.find(data_path, index=index)
        if fc is not None:
            self.curves.remove(fc)


def remove_fcurve(id_data, fc):
    curves = fcurves(id_data)
    if curves is not None:
        curves.remove(fc)


def all_fcurves(action):
    """Every F-curve of an action, on either API."""
    if not SLOTTED:
        return list(action.fcurves)
    out = []
    for layer in action.layers:
        for strip in layer.strips:
            for bag in strip.channelbags:
                out.extend(bag.fcurves)
    return out
