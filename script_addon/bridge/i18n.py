"""UI strings through Blender's translation API.

Literal ``text=`` of panel labels and operators are translated by Blender
itself. What Blender does not translate goes through these: :func:`iface`
for interface text made from a format (``iface("%s: not read yet") % name``,
translating the format, not the result), :func:`rpt` for operator reports.
Without a translation for the user's language they return the text as it is.
"""

from __future__ import annotations

from bpy.app import translations as _translations

iface = _translations.pgettext_iface
tip = _translations.pgettext_tip
#: Reports (Blender 4.x+ has pgettext_rpt; older ones translate reports as tips).
rpt = getattr(_translations, "pgettext_rpt", _translations.pgettext_tip)
