"""Showing results in the open editors (no computation): colour attributes in the 3D views and
histogram PNGs as images in the Image Editors, the way every GAMer display does it."""
import os

import bpy


def view3d_spaces(context):
    """The 3D view spaces of the context's screen (of every screen when there is none, as in
    background mode)."""
    screens = [context.screen] if context.screen is not None else list(bpy.data.screens)
    for screen in screens:
        for area in screen.areas:
            if area.type == 'VIEW_3D':
                for space in area.spaces:
                    if space.type == 'VIEW_3D':
                        yield space


def show_attribute_colors(context):
    """Sets every 3D view to Solid shading with Attribute colour (the active colour attribute of
    each mesh); returns how many views were set."""
    n = 0
    for space in view3d_spaces(context):
        space.shading.type = 'SOLID'
        space.shading.color_type = 'VERTEX'   # shown as "Attribute" (3.2+, 4.x, 5.x)
        n += 1
    return n


def show_histogram_image(context, png, name):
    """Loads the PNG as image `name` (replacing an earlier one), packs it into the .blend, deletes
    the file and shows the image in every open Image Editor; returns the image."""
    img = bpy.data.images.get(name)
    if img is not None:
        bpy.data.images.remove(img)
    img = bpy.data.images.load(png, check_existing=False)
    img.name = name
    img.pack()
    os.remove(png)
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == 'IMAGE_EDITOR':
                area.spaces.active.image = img
    return img
