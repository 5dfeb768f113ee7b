"""Numerical core of vtb: element matrices, assembly, vehicle, time integration.

Imports numpy and scipy only. Every function takes arrays or dataclasses and returns arrays;
nothing here reads or writes files, prints, or plots.

Conventions (see docs/model.md): SI units; vertical displacements positive DOWNWARD; x along the
bridge from its left support; t = 0 when the leading axle is at x = 0.
"""
