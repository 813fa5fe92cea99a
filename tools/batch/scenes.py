"""Scene specifications of a matrix, resolved on the machine that renders them.

    scenes/cornell_box.gltf                   a path inside the repository (or an absolute path)
    shared:chinesedragon/chinesedragon.gltf   a scene of the shared folder beside the repository
    make_scene:--spheres 16 --subdiv 6        written once by tools/make_scene.py into the scene cache

A cell carries the specification, not a path, so that a worker on another machine with its own checkout
finds the same scene; a generated scene is rebuilt there from the same arguments (make_scene.py is
deterministic), and its name says how it was made.
"""
import os
import pathlib
import re
import shlex
import subprocess
import sys
import threading

REPO = pathlib.Path(__file__).resolve().parent.parent.parent
SHARED_SCENES = REPO.parent / "shared" / "scenes"
DEFAULT_CACHE = REPO / "build" / "comparison" / "scenes"
_MAKE_SCENE = "make_scene:"
_SHARED = "shared:"
_generate_lock = threading.Lock()


def label(spec):
    """A short name for tables: the file's stem, or the generated scene's name."""
    if spec.startswith(_MAKE_SCENE):
        return generated_name(spec)
    return pathlib.PurePath(spec.split(":", 1)[-1] if spec.startswith(_SHARED) else spec).stem


def generated_name(spec):
    """spheres-16-subdiv-6 for 'make_scene:--spheres 16 --subdiv 6'."""
    words = [w.lstrip("-") for w in shlex.split(spec[len(_MAKE_SCENE):])]
    return re.sub(r"[^A-Za-z0-9.]+", "-", "-".join(words)).strip("-") or "scene"


def resolve(spec, cache=None):
    """The file to render for SPEC, generating it first when it is a make_scene: scene not yet made."""
    if spec.startswith(_MAKE_SCENE):
        cache = pathlib.Path(cache or os.environ.get("RENDERTOOL_SCENE_CACHE") or DEFAULT_CACHE)
        path = cache / (generated_name(spec) + ".glb")
        with _generate_lock:
            if not path.is_file():
                cache.mkdir(parents=True, exist_ok=True)
                partial = path.with_name(path.stem + ".partial.glb")
                command = [sys.executable, str(REPO / "tools" / "make_scene.py"),
                           *shlex.split(spec[len(_MAKE_SCENE):]), str(partial)]
                result = subprocess.run(command, capture_output=True, text=True)
                if result.returncode != 0:
                    raise RuntimeError(f"make_scene.py failed for '{spec}': {result.stderr.strip()}")
                partial.replace(path)  # a half-written scene never looks finished
        return path
    if spec.startswith(_SHARED):
        path = SHARED_SCENES / spec[len(_SHARED):]
    else:
        path = pathlib.Path(spec)
        if not path.is_absolute():
            path = REPO / path
    if not path.is_file():
        raise RuntimeError(f"scene '{spec}' is not a file here ({path})")
    return path
