# A grid cell of a home map: x = column, y = row, row 0 at the map origin (bottom).
# The cell's centre in frame `map` is origin + (x + 0.5, y + 0.5) * resolution.

int32 x  # column [cells]
int32 y  # row [cells]
