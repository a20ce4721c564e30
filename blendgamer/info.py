"""Static data for the Info panel: the add-on version and how to cite GAMer (data only)."""

ADDON_VERSION = (0, 1, 0)   # keep equal to bl_info["version"] and blender_manifest.toml

# Each entry: the reference as one string (the Info panel wraps it to the sidebar width) and a link.
CITATIONS = (
    {
        "text": "Lee C.T., Laughlin J.G., Moody J.B., Amaro R.E., McCammon J.A., Holst M.J., "
                "Rangamani P. An Open Source Mesh Generation Platform for Biophysical Modeling "
                "Using Realistic Cellular Geometries. Biophys. J. 118(5): 1003-1008 (2020).",
        "url": "https://doi.org/10.1016/j.bpj.2019.11.3400",
    },
    {
        "text": "Lee C.T., Laughlin J.G., Angliviel de La Beaumelle N., Amaro R.E., "
                "McCammon J.A., Ramamoorthi R., Holst M., Rangamani P. 3D mesh processing using "
                "GAMer 2 to enable reaction-diffusion simulations in realistic cellular "
                "geometries. PLoS Comput. Biol. 16(4): e1007756 (2020).",
        "url": "https://doi.org/10.1371/journal.pcbi.1007756",
    },
)
