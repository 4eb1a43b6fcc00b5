"""The compiled loops' switch and decorator (core/compiled.py)."""
from __future__ import annotations

import importlib
import inspect

import numpy as np
import pytest

from pkblc_ros.core import compiled
from fresh_process import fresh_python  # noqa: I100 (test-local module)


def test_a_loop_compiles_in_memory_where_numba_cannot_cache(monkeypatch):
    """numba refuses ``cache=True`` when no cache directory is writable (a read-only install
    with a read-only home): the loop is compiled without a cache instead of failing the import
    of every law."""
    if compiled.numba is None:
        pytest.skip('numba is not installed')
    real = compiled.numba.njit
    asked = []

    def njit(*args, **options):
        asked.append(options.get('cache'))
        if options.get('cache'):
            raise RuntimeError('cannot cache function: no locator available for file')
        return real(*args, **options)

    monkeypatch.setattr(compiled.numba, 'njit', njit)

    def twice(x):
        return 2.0 * x

    loop = compiled.jit(twice)
    assert asked == [True, False]
    assert loop(1.5) == 3.0 and loop.py_func is twice


KERNEL_MODULES = ('pkblc_ros.core.trajectories.window_kernel', 'pkblc_ros.core.robot_kernel',
                  'pkblc_ros.core.laws.mpc_grid_kernel', 'pkblc_ros.core.laws.mppi_kernels')


def _names(code):
    """The global and attribute names a code object and the code nested in it read."""
    names = set(code.co_names)
    for const in code.co_consts:
        if hasattr(const, 'co_names'):
            names |= _names(const)
    return names


@pytest.mark.parametrize('module', KERNEL_MODULES)
def test_no_loop_reads_a_value_of_another_module(module):
    """numba freezes the globals a loop reads into its cached code and checks only the loop's
    own module for changes: a loop reads no global but a module (numpy) or a loop of its own
    module, so an edit elsewhere (e.g. the column order of the path's table) cannot leave a
    stale compiled loop behind."""
    mod = importlib.import_module(module)
    loops = [getattr(v, 'py_func', v) for v in vars(mod).values()
             if getattr(getattr(v, 'py_func', v), '__module__', None) == module
             and inspect.isfunction(getattr(v, 'py_func', v))]
    assert loops
    for fn in loops:
        for name in _names(fn.__code__) & set(fn.__globals__):
            value = fn.__globals__[name]
            own = getattr(getattr(value, 'py_func', None), '__module__', None) == module
            assert inspect.ismodule(value) or own, (fn.__name__, name)


def _spy(monkeypatch, module, name):
    """Count the calls of ``module.name`` (still calling it)."""
    real = getattr(module, name)
    calls = []

    def spy(*args):
        calls.append(1)
        return real(*args)

    monkeypatch.setattr(module, name, spy)
    return calls


def test_the_switch_is_read_by_every_path_when_it_chooses(monkeypatch):
    """Setting :data:`compiled.ENABLED` at run time switches every compiled path, also after
    the path ran (and cached its choice) the other way."""
    if compiled.numba is None:
        pytest.skip('numba is not installed')
    from pkblc_ros.core import robot_kernel
    from pkblc_ros.core.laws import make_law, mpc_grid_kernel, Reference
    from pkblc_ros.core.robot import arc_integrator, RobotParams, saturator
    from pkblc_ros.core.trajectories import make_trajectory, window_kernel
    traj = make_trajectory('circle')
    geo = traj.geometry
    law = make_law('mpc_grid')
    robot = RobotParams(v_max=0.9871)                  # a model no other test caches
    spies = {name: _spy(monkeypatch, module, name) for module, name in (
        (window_kernel, 'window_closest'), (window_kernel, 'at_arclength'),
        (robot_kernel, 'saturate'), (robot_kernel, 'arc_start'),
        (mpc_grid_kernel, 'best_candidate'))}
    pose = np.array([[1.0, 0.1, 0.2]])
    cmd = np.array([[0.5, 0.3]])
    for enabled in (True, False, True, False):
        monkeypatch.setattr(compiled, 'ENABLED', enabled)
        for calls in spies.values():
            calls.clear()
        geo.closest(pose[:, :2], np.array([3]))
        geo.at_arclength(np.array([0.5]))
        saturator(robot)(cmd)
        arc_integrator(0.02)(pose, cmd)
        law.choose(0.0, pose, Reference.of(traj, 0.0), 0.02)
        assert {name: bool(calls) for name, calls in spies.items()} == dict.fromkeys(
            spies, enabled), enabled


def test_switched_off_no_loop_module_and_no_numba_is_imported():
    """With ``PKBLC_NUMBA=0`` a process that prepares and simulates laws with compiled loops
    imports neither a module of loops nor numba."""
    code = ('import sys\n'
            'import numpy as np\n'
            'from pkblc_ros.core.laws import make_law\n'
            'from pkblc_ros.core.sim import simulate\n'
            'from pkblc_ros.core.trajectories import make_trajectory\n'
            "traj = make_trajectory('circle')\n"
            's = traj.sample(np.array([0.0]))\n'
            'pose = np.array([[s.x[0], s.y[0], s.theta[0]]])\n'
            "for name in ('pid', 'pure_pursuit', 'mpc_grid', 'mppi'):\n"
            '    law = make_law(name)\n'
            '    law.prepare(traj, 0.02)\n'
            '    simulate(law, traj, pose, steps=3)\n'
            "print(sorted(m for m in sys.modules if m == 'numba' or m.endswith(\n"
            "    ('_kernel', '_kernels'))))\n")
    assert fresh_python(code, numba=False) == ['[]']


def test_a_short_run_without_loops_does_not_import_numba():
    """Runs of a law without loops of its own saturate and integrate in numpy where numba is not
    imported yet, until the process's runs reach :data:`compiled.IMPORT_STEPS` steps: then they
    import it and run compiled, the same values."""
    if compiled.numba is None:
        pytest.skip('numba is not installed')
    code = ('import sys\n'
            'import numpy as np\n'
            'from pkblc_ros.core import compiled\n'
            'from pkblc_ros.core.laws import make_law\n'
            'from pkblc_ros.core.sim import simulate\n'
            'from pkblc_ros.core.trajectories import make_trajectory\n'
            'compiled.IMPORT_STEPS = 40\n'
            "traj = make_trajectory('circle')\n"
            's = traj.sample(np.array([0.0]))\n'
            'pose = np.array([[s.x[0], s.y[0], s.theta[0]]])\n'
            "law = make_law('pid')\n"
            "short = simulate(law, traj, pose, steps=39, record='full')\n"
            "print('numba' in sys.modules)\n"
            "again = simulate(law, traj, pose, steps=39, record='full')\n"
            "print('numba' in sys.modules)\n"
            'print(np.array_equal(short.pose, again.pose),'
            ' np.array_equal(short.final_pose, again.final_pose))\n')
    assert fresh_python(code) == ['False', 'True', 'True', 'True']
