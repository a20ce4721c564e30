"""Declarations of a value that applies only when its checkbox is on (Tetrahedralize's Max Volume,
a domain's volume constraint, the volume import's voxel size and origin), no behaviour.

The checkbox and its value are made together, so every such pair is declared the same way: the
checkbox off by default, the value beside it; a positive value (a volume, a length) can be dragged
down to 1e-6 but not to 0 or below. Class bodies take the pairs through property_mixin, as
Blender collects the properties of a class from the annotations of its bases too.
"""
from bpy.props import BoolProperty, FloatProperty


def _options(options):
    # Blender's own default ({'ANIMATABLE'}) where the caller gives none.
    return {} if options is None else {"options": options}


def optional_value(switch_key, switch_name, switch_description, value_key, value, options=None):
    """{switch_key: the checkbox (off), value_key: value}; options are the checkbox's Blender
    property options (the caller gives the value its own)."""
    return {
        switch_key: BoolProperty(name=switch_name, description=switch_description, default=False,
                                 **_options(options)),
        value_key: value,
    }


def positive_value(name, default, description, options=None):
    """A float for a positive quantity: typed no lower than 0, dragged no lower than 1e-6."""
    return FloatProperty(name=name, description=description, default=default, min=0.0, soft_min=1e-6,
                         **_options(options))


def property_mixin(name, properties):
    """A class named name whose annotations are properties ({key: bpy property}), to be a base of
    an Operator or PropertyGroup."""
    return type(name, (), {"__annotations__": dict(properties)})
