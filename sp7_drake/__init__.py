"""sp7-drake: simulator and verifier for the SP7 VR motion simulator, built on Drake."""

from sp7_drake._jit_cache import configure as _configure_jit_cache

__version__ = "0.1.0"

_configure_jit_cache()
