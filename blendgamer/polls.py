"""The operators' polls: what must be active before a button works, with the reason as the poll
message (Blender shows it in the button's tooltip)."""
from . import metadata


def active_mesh(cls, context, writable=False):
    """True when the active object is a mesh (and, with writable, the file is not read-only);
    otherwise False with the reason."""
    obj = context.active_object
    if obj is None or obj.type != 'MESH':
        cls.poll_message_set("Select a mesh object")
        return False
    return not writable or metadata.poll_writable(cls)


def check(cls, ok, reason):
    """ok, with reason as the poll message when it is False."""
    if not ok:
        cls.poll_message_set(reason)
    return ok
