"""pygamer sets libgomp's wait policy to passive before it loads _core (pygamer/_openmp.py), unless
the user set one. libgomp itself says what it took when OMP_DISPLAY_ENV is VERBOSE: passive means
a spin count of 0 (unset, libgomp shows the policy as PASSIVE too but spins 300,000 times)."""
import os
import subprocess
import sys


def libgomp_settings(**env):
    environment = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    environment.update(OMP_DISPLAY_ENV="VERBOSE", **env)
    run = subprocess.run([sys.executable, "-c", "import pygamer"], env=environment, capture_output=True,
                         text=True, check=True)
    return run.stderr


def test_threads_wait_without_spinning_by_default():
    assert "GOMP_SPINCOUNT = '0'" in libgomp_settings()


def test_a_policy_the_user_set_wins():
    settings = libgomp_settings(OMP_WAIT_POLICY="ACTIVE")
    assert "OMP_WAIT_POLICY = 'ACTIVE'" in settings
    assert "GOMP_SPINCOUNT = '0'" not in settings
