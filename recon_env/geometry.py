"""Geometry: the local east-north-up frame (metres, radians clockwise from north) and its
tie to latitude and longitude on the WGS84 ellipsoid (:class:`LocalFrame`), which the JSBSim
backend and the Tacview recorder share.

Compiled by ``setup.py`` (Cython, untyped) with the other modules of the kinematic step, which
must run some 50 times faster than the JSBSim one; the same file runs interpreted without it.
"""

from __future__ import annotations

import math

TWO_PI = 2.0 * math.pi


def wrap_angle(a: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (a + math.pi) % TWO_PI - math.pi


def bearing(e0: float, n0: float, e1: float, n1: float) -> float:
    """Bearing from point 0 to point 1, clockwise from north, in [-pi, pi]."""
    return math.atan2(e1 - e0, n1 - n0)


def distance(e0: float, n0: float, e1: float, n1: float) -> float:
    """Horizontal distance between two points, as the world computes it (the expression the
    compiled and the interpreted paths round alike; ``math.hypot``'s algorithm is CPython's own)."""
    de, dn = e1 - e0, n1 - n0
    return math.sqrt(de * de + dn * dn)


# JSBSim's WGS84 ellipsoid (FGInertial's feet values), so our geodesy and the FDM's agree.
_FT = 0.3048
_WGS84_A = 20925646.32546 * _FT
_WGS84_E2 = 1.0 - (20855486.5951 / 20925646.32546) ** 2


class LocalFrame:
    """East-north-up tangent plane at a geodetic origin on the WGS84 ellipsoid."""

    def __init__(self, lat0: float, lon0: float) -> None:
        self.lat0, self.lon0 = lat0, lon0
        self._origin = ecef_m(lat0, lon0)
        self._s0, self._c0 = math.sin(lat0), math.cos(lat0)
        self._sl0, self._cl0 = math.sin(lon0), math.cos(lon0)

    @classmethod
    def from_degrees(cls, lat_deg: float, lon_deg: float) -> LocalFrame:
        """Frame whose origin is at ``lat_deg``, ``lon_deg``."""
        if not (-89.0 <= lat_deg <= 89.0 and -180.0 <= lon_deg <= 180.0):
            raise ValueError(
                f"origin_lat_deg/origin_lon_deg: expected [-89, 89] x [-180, 180], "
                f"got ({lat_deg}, {lon_deg})"
            )
        return cls(math.radians(lat_deg), math.radians(lon_deg))

    def _rotate(self, dx: float, dy: float, dz: float) -> tuple[float, float]:
        s0, c0, sl0, cl0 = self._s0, self._c0, self._sl0, self._cl0
        return -sl0 * dx + cl0 * dy, -s0 * cl0 * dx - s0 * sl0 * dy + c0 * dz

    def to_local(self, lat: float, lon: float) -> tuple[float, float, float]:
        """Return (east, north, convergence) of the ground point at ``lat``, ``lon`` (rad).

        ``convergence`` is the angle (rad, clockwise) from the origin's north to
        the local north: ENU heading = true heading + convergence.
        """
        x, y, z = ecef_m(lat, lon)
        x0, y0, z0 = self._origin
        east, north = self._rotate(x - x0, y - y0, z - z0)
        s, c = math.sin(lat), math.cos(lat)
        ne, nn = self._rotate(-s * math.cos(lon), -s * math.sin(lon), c)
        return east, north, math.atan2(ne, nn)

    def to_geodetic(self, east: float, north: float) -> tuple[float, float]:
        """Return (lat, lon) in rad of the ground point at ``east``, ``north`` (m)."""
        sin0 = math.sin(self.lat0)
        w = math.sqrt(1.0 - _WGS84_E2 * sin0 * sin0)
        meridian = _WGS84_A * (1.0 - _WGS84_E2) / w**3
        normal = _WGS84_A / w * math.cos(self.lat0)
        lat, lon = self.lat0 + north / meridian, self.lon0 + east / normal
        for _ in range(20):
            e, n, _conv = self.to_local(lat, lon)
            de, dn = east - e, north - n
            if abs(de) < 1e-6 and abs(dn) < 1e-6:
                break
            lat += dn / meridian
            lon += de / normal
        return lat, lon


def ecef_m(lat: float, lon: float, height_m: float = 0.0) -> tuple[float, float, float]:
    """WGS84 earth-centred earth-fixed coordinates (m) of geodetic ``lat``, ``lon`` (rad)."""
    sin_lat, cos_lat = math.sin(lat), math.cos(lat)
    n = _WGS84_A / math.sqrt(1.0 - _WGS84_E2 * sin_lat * sin_lat)
    r = (n + height_m) * cos_lat
    return r * math.cos(lon), r * math.sin(lon), (n * (1.0 - _WGS84_E2) + height_m) * sin_lat
