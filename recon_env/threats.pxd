# C declarations of the threats, cimported by recon_env.world (see threats.py).

cdef class Threat:
    cdef public object name, kill, spec
    cdef public bint is_air
    cdef public double east, north, altitude
    # what the last assess_c found besides the level: range (m) and "near"
    cdef public double last_range
    cdef public bint last_near

    cdef int assess_c(self, double east, double north, double altitude)


cdef class GroundSite(Threat):
    cdef public double detection_radius, tracking_radius, engagement_radius

    cdef int assess_c(self, double east, double north, double altitude)


cdef class EnemyAircraft(Threat):
    cdef public list route
    cdef public Py_ssize_t index
    cdef public double heading
    cdef double[::1] _route  # the route's points, flat (east, north) pairs
    cdef double _speed, _radar_range, _track_range, _weapon_range, _radar_cone, _max_turn_rate

    cdef int assess_c(self, double east, double north, double altitude)
    cdef void move_c(self, double dt, int mode, bint has_chase, double chase_e, double chase_n)
