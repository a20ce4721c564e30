"""The values that apply only when their checkbox is on (blendgamer/optional_props.py), as Blender
registered them: the checkbox off by default beside its value, with the property options of the
group that holds them, and a positive value that cannot be typed below 0."""
import bpy
import pytest

TET_PAIRS = [  # (checkbox, its label, value, its label, default)
    ("use_max_volume", "Global Max Volume", "max_volume", "Max Volume", 1.0),
    ("use_surface_size", "Fixed Surface Size", "surface_size", "Surface Size", 1.0),
    ("use_max_size", "Max Size", "max_size", "Max Size", 10.0),
]


def check_pair(props, switch, switch_name, value, value_name):
    s, v = props[switch], props[value]
    assert (s.type, s.name, s.default) == ('BOOLEAN', switch_name, False)
    assert v.name == value_name
    return s, v


def check_positive(v, default):
    assert v.type == 'FLOAT' and v.default == pytest.approx(default)
    assert v.hard_min == 0.0 and v.soft_min == pytest.approx(1e-6)


@pytest.mark.parametrize("switch,switch_name,value,value_name,default", TET_PAIRS)
def test_tetrahedralize_pairs_are_animatable_in_the_scene_and_skip_save_in_the_operator(
        switch, switch_name, value, value_name, default):
    scene = bpy.context.scene.gamer.tet.bl_rna.properties
    operator = bpy.ops.gamer.tetrahedralize.get_rna_type().properties
    for props, in_operator in ((scene, False), (operator, True)):
        for p in check_pair(props, switch, switch_name, value, value_name):
            assert p.is_skip_save is in_operator and p.is_animatable is not in_operator, p.identifier
        check_positive(props[value], default)


def test_domain_volume_constraint():
    from blendgamer.domain_props import GAMerDomain
    props = GAMerDomain.bl_rna.properties
    s, v = check_pair(props, "use_volume_constraint", "Constrain Volume", "volume_constraint", "Max Volume")
    assert s.description == "Limit the volume of the tetrahedra of this region"
    check_positive(v, 10.0)


@pytest.mark.parametrize("key,label,default", [("voxel_size", "Voxel Size", (1.0, 1.0, 1.0)),
                                               ("origin", "Origin", (0.0, 0.0, 0.0))])
def test_volume_import_overrides_of_the_files_geometry(key, label, default):
    props = bpy.ops.import_scene.gamer_volume.get_rna_type().properties
    s, v = check_pair(props, f"override_{key}", f"Override {label}", key, label)
    assert s.description == f"Use the {label.lower()} below instead of the file's"
    assert tuple(v.default_array) == default
