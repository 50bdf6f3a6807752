"""pytest settings of the repository that cannot live in pyproject.toml's addopts.

The chapter notebooks in book/ are checked by nbval in lax mode (only cells marked
``# NBVAL_CHECK_OUTPUT`` are compared) with the kernel of the running environment. Set here,
when nbval is loaded, rather than as ``--nbval-lax --nbval-current-env`` in addopts, so that
``python -m pytest tests -p no:nbval`` (the unit tests alone) still starts.
"""


def pytest_configure(config):
    if config.pluginmanager.hasplugin("nbval"):
        config.option.nbval_lax = True
        config.option.nbval_current_env = True
