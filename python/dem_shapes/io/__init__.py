"""Output of simulation data for other tools (ParaView: :mod:`dem_shapes.io.vtk`)."""
