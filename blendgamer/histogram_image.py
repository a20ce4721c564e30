"""Histogram images in the .blend: a PNG that pygamer plots, packed into an image datablock of a
fixed name (replaced on each run) and shown in every Image Editor."""
import os
import tempfile

import bpy


def plot(pygamer, values, label, signed, user_path=""):
    """Plots the histogram of values to a temporary PNG (and to user_path, a Blender path, when
    given); returns the temporary file's path, for show()."""
    png = os.path.join(tempfile.gettempdir(), f"gamer_histogram_{os.getpid()}.png")
    pygamer.plot_values_histogram(values, png, label=label, signed=signed)
    if user_path:
        pygamer.plot_values_histogram(values, bpy.path.abspath(user_path), label=label,
                                      signed=signed)
    return png


def show(context, png, name):
    """Packs png as the image `name` (an older one of that name is removed), deletes the file and
    shows the image in every Image Editor; returns the image."""
    old = bpy.data.images.get(name)
    if old is not None:
        bpy.data.images.remove(old)
    img = bpy.data.images.load(png, check_existing=False)
    img.name = name
    img.pack()
    os.remove(png)
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == 'IMAGE_EDITOR':
                area.spaces.active.image = img
    return img
