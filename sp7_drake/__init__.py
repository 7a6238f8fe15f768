"""sp7-drake: simulator and verifier for the SP7 VR motion simulator, built on Drake."""

__version__ = "0.1.0"
