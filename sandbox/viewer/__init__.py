"""Gait viewing: meshcat replays (offline HTML, live server, notebook cells) and matplotlib plots.

Modules: `meshes` (trimesh boxes of the morphology, exported to assets/meshes/), `scene` (the
meshcat scene), `animation` (the looping replay), `html` (one self-contained page), `serve` (a
live meshcat server), `notebook` (inline cells), `plots` (path, joint angles, contacts) and
`synthetic` (a scripted trot for viewing without the simulator). meshcat is imported only inside
the functions that use it.
"""
