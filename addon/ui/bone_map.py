"""The bone mapping UI, drawn alike by the Example Set's and Generate's
Bone Mapping panels: both show the armature's one mapping
(``armature.midimotion_bone_map``)."""

from ..props.bone_map import BONE_ROLES


def draw_bone_map(layout, obj, units=False):
    """Draws the bone mapping of armature object ``obj``: Detect Bones, the
    convention found, one bone field per role (searched among ``obj``'s
    bones) and, with ``units``, the metres per unit (only takes read from an
    Action use them). A linked armature's mapping is shown read-only."""
    if obj is None or obj.type != "ARMATURE":
        layout.label(text="Select an armature", icon="INFO")
        return
    data = obj.data
    bone_map = data.midimotion_bone_map
    editable = data.library is None
    users = "" if data.users < 2 else " (shared by %d objects)" % data.users
    layout.label(text="%s: armature %s%s" % (obj.name, data.name, users), icon="ARMATURE_DATA")
    if not editable:
        layout.label(text="Linked: make a library override to edit", icon="LIBRARY_DATA_DIRECT")
    row = layout.row()
    row.enabled = editable
    row.operator("midimotion.detect_bones", icon="VIEWZOOM").armature = obj.name
    if bone_map.convention:
        row.label(text="Detected: %s" % bone_map.convention)
    col = layout.column()
    col.use_property_split = True
    col.use_property_decorate = False
    col.enabled = editable
    for role, _label, _description in BONE_ROLES:
        col.prop_search(bone_map, role, data, "bones")
    if units:
        col.prop(bone_map, "metres_per_unit")
