"""A tiny deterministic raster for drawing floor plans as ROS map_server PGM images.

Coordinates are map metres (x right, y up). The canvas starts unknown; rectangles are painted
free, occupied or unknown in order. Shared by maps/*/make_*.py; needs only the standard library.
"""

FREE = 254
OCCUPIED = 0
UNKNOWN = 205


class Canvas:
    def __init__(self, x0, y0, x1, y1, resolution):
        self.res = resolution
        self.ox, self.oy = x0, y0
        self.w = self._px(x1 - x0)
        self.h = self._px(y1 - y0)
        self.rows = [bytearray([UNKNOWN]) * self.w for _ in range(self.h)]

    def _px(self, metres):
        # Half-up rounding of metres/resolution; all plan coordinates are multiples of 0.05.
        return int(metres / self.res + 0.5)

    def rect(self, x0, y0, x1, y1, value):
        """Paints [x0, x1) × [y0, y1) (metres)."""
        c0, c1 = self._px(x0 - self.ox), self._px(x1 - self.ox)
        r0, r1 = self._px(y0 - self.oy), self._px(y1 - self.oy)
        for r in range(max(r0, 0), min(r1, self.h)):
            row = self.rows[self.h - 1 - r]  # image row 0 is the top (largest y)
            for c in range(max(c0, 0), min(c1, self.w)):
                row[c] = value

    def write_pgm(self, path, comment):
        with open(path, "wb") as f:
            f.write(b"P5\n# %s\n%d %d\n255\n" % (comment.encode(), self.w, self.h))
            for row in self.rows:
                f.write(bytes(row))


def write_boxes(path, header, boxes):
    """boxes: (name, x0, y0, z0, x1, y1, z1) in metres."""
    with open(path, "w") as f:
        f.write(header)
        f.write("boxes:\n")
        for name, x0, y0, z0, x1, y1, z1 in boxes:
            f.write("  - {name: %s, min: [%.2f, %.2f, %.2f], max: [%.2f, %.2f, %.2f]}\n"
                    % (name, x0, y0, z0, x1, y1, z1))
