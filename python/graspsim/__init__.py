"""graspsim from Python: load and change scenes, run them offline, tick a session step by step.

    import graspsim
    scene = graspsim.load_scene("scenes/examples/pinch_sphere.json")
    scene.set("/objects/0/mass_kg", 0.2)        # validated as a file is: SceneError names the field
    result = graspsim.run(scene)                # offline, the GIL released
    result.summary, result.expectations, result.state_hash, result.columns["t_s"]

See python/README.md.
"""
from ._core import (  # noqa: F401  (the API)
    Result,
    Scene,
    SceneError,
    Session,
    SessionError,
    load_scene,
    run,
    scene_from_dict,
)

for _name in ("Result", "Scene", "SceneError", "Session", "SessionError"):
    globals()[_name].__module__ = __name__  # graspsim.SceneError in tracebacks, not graspsim._core.SceneError
del _name

# graspsim.sweep is the function (the submodule's, bound after it loads; Dask is imported only
# when a sweep runs)
from graspsim.sweep import sweep  # noqa: E402

__all__ = ["Result", "Scene", "SceneError", "Session", "SessionError", "load_scene", "run", "scene_from_dict", "sweep"]
