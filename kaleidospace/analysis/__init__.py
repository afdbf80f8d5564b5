"""What we learn: frames, flows, topology, energies, the circle test, tables and reports."""
