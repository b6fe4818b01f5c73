# Figures rendered from the simulation's own geometry and contacts (paper 3, 14).
