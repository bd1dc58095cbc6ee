# An edge of the section connectivity graph: two sections that touch through free cells,
# with the boundary points (paper) on each side of the shared border.

string section_a
string section_b
Cell[] boundary_a  # free cells of section_a with a 4-neighbour in section_b
Cell[] boundary_b  # free cells of section_b with a 4-neighbour in section_a
