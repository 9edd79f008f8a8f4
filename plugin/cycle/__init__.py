"""Aerothermodynamic component library (AIR4548B 4.3) and engine assemblies."""
