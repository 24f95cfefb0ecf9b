"""
Which of the hot modules run compiled, and the switch back to source.

The model and the loop are written once, in Python.  Where Cython is
installed at build time, `setup.py` also compiles the modules that one
tick runs through (`HOT_MODULES`) into extension modules, from the same
sources with Python's own semantics (no annotation typing, no .pxd): each
`foo.py` gets a `foo.<abi>.so` beside it, which Python's import prefers.
That makes `FeedbackLoop.tick` about 1.6 times as fast (docs/performance.md);
nothing else changes, and without Cython the package runs from source.

Source is used instead of the extension modules when
- the environment has `STEER_FEEDBACK_PURE=1` (for coverage, line
  profiling, debugging, and the tests that compare the two), or
- any extension module is older than its source (an edit since the last
  build): the whole package then runs from source, with a warning, so an
  edit is never shadowed by a stale build.

No ROS import here: `steer_feedback/__init__.py` calls `select()` before
any submodule is imported.
"""

import importlib.machinery
import os
import sys
import warnings

PURE_VARIABLE = 'STEER_FEEDBACK_PURE'

# The modules one tick of FeedbackLoop runs through, for each model
# configuration (paper, at-speed, axle).  Cold modules (parameter checks,
# .tir reading, the tools, the node) stay source.
HOT_MODULES = tuple(
    ['steer_feedback.model.' + name for name in (
        'contact_patch', 'jagt', 'magic_formula', 'slip', 'vehicle',
        'combined', 'axle', 'steering_system')]
    + ['steer_feedback.feedback.' + name for name in (
        'loop', 'inputs', 'integration', 'road_wheel', 'front_axle',
        'output', 'sources')])

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
_ROOT = os.path.dirname(PACKAGE_DIR)

# Why source is in use, once select() has run: None (the build is used
# where it exists), 'requested' or 'stale'.
source_reason = None


def source_path(module):
    """Return the .py file of one of HOT_MODULES in this tree."""
    return os.path.join(_ROOT, *module.split('.')) + '.py'


def extension_path(module):
    """Return the extension module built from `module` here, or None."""
    stem = os.path.join(_ROOT, *module.split('.'))
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        if os.path.exists(stem + suffix):
            return stem + suffix
    return None


def stale_modules():
    """Return HOT_MODULES whose extension module is older than the source."""
    stale = []
    for module in HOT_MODULES:
        built = extension_path(module)
        if built is not None and (os.path.getmtime(built)
                                  < os.path.getmtime(source_path(module))):
            stale.append(module)
    return stale


def _source_only_hook(path):
    """Path hook: this package's folders, without extension modules."""
    folder = os.path.abspath(path)
    if folder != PACKAGE_DIR and not folder.startswith(PACKAGE_DIR + os.sep):
        raise ImportError('not a steer_feedback folder')
    machinery = importlib.machinery
    return machinery.FileFinder(
        folder, (machinery.SourceFileLoader, machinery.SOURCE_SUFFIXES),
        (machinery.SourcelessFileLoader, machinery.BYTECODE_SUFFIXES))


def _use_source():
    if _source_only_hook not in sys.path_hooks:
        sys.path_hooks.insert(0, _source_only_hook)
    for folder in list(sys.path_importer_cache):
        if os.path.abspath(folder).startswith(PACKAGE_DIR):
            del sys.path_importer_cache[folder]


def select():
    """Use source instead of the build where asked or where it is stale."""
    global source_reason
    if os.environ.get(PURE_VARIABLE, '') not in ('', '0'):
        source_reason = 'requested'
    else:
        stale = stale_modules()
        if not stale:
            return
        source_reason = 'stale'
        warnings.warn(
            f'steer_feedback runs from source: {len(stale)} compiled '
            f'module(s) are older than their source ({stale[0]}, ...); '
            f'`make compiled` rebuilds them', RuntimeWarning, stacklevel=3)
    _use_source()


def loaded():
    """Map each loaded module of HOT_MODULES to whether it is compiled."""
    suffixes = tuple(importlib.machinery.EXTENSION_SUFFIXES)
    return {name: getattr(sys.modules[name], '__file__', '').endswith(suffixes)
            for name in HOT_MODULES if name in sys.modules}


def summary():
    """Return one line for the logs: compiled or source, and why."""
    modules = loaded()
    compiled = sum(modules.values())
    if modules and compiled == len(modules):
        return f'model code compiled ({compiled} modules, Cython)'
    if source_reason == 'requested':
        why = f'{PURE_VARIABLE}=1'
    elif source_reason == 'stale':
        why = 'the build is older than the source; `make compiled` rebuilds it'
    elif compiled:
        why = f'only {compiled} of {len(modules)} modules are compiled'
    else:
        why = 'not compiled; `make compiled` or a colcon build with Cython compiles it'
    return f'model code runs from source ({why})'
