"""props of the MIDI Motion add-on (see the package docstring for registration)."""


def properties_on(owner, **properties):
    """A props module's ``(register, unregister)``: each of ``properties``
    (name=bpy.props.XProperty(...)) is added to the Blender type ``owner``
    (``bpy.types.Scene``, ``bpy.types.Armature``) in the order given, and
    removed in the reverse order (one that is already gone is skipped)."""

    def register():
        for name, prop in properties.items():
            setattr(owner, name, prop)

    def unregister():
        for name in reversed(list(properties)):
            if hasattr(owner, name):
                delattr(owner, name)

    return register, unregister
