# C declarations of the world, cimported by the compiled episode runner (see world.py).

from recon_env.flight.kinematic cimport KinematicFlightModel
from recon_env.threats cimport EnemyAircraft, GroundSite, Threat


cdef class Blue:
    cdef public object spec, flight, name, flags, outcome, killed_by, bonus
    cdef public Py_ssize_t n_threats, waypoint, search_index, threat_level
    cdef public double dwell_s, transmit_s, distance_flown
    cdef public bint sensor_narrow, returned, aborted, fuel_low, left_home
    # one entry per threat (array.array; the typed views below are the same memory)
    cdef public object levels, ranges, near, engaged_s
    # the aircraft state (AircraftState's fields); ``state`` builds the dataclass
    cdef public double east, north, altitude, heading, speed, fuel_kg, bank, pitch, climb_rate
    cdef public double cruise_speed, full_fuel_kg
    cdef double exposure[3]
    cdef double hold_alt
    cdef bint holding
    cdef int goal  # the goal-directed manoeuvre flown last (-1: none yet)
    cdef KinematicFlightModel kinematic
    cdef signed char[::1] _flags, _near
    cdef int[::1] _levels
    cdef double[::1] _ranges, _engaged
    # this decision step's command
    cdef bint stepping, has_setpoint
    cdef int manoeuvre, sensor, comms
    cdef double sp_heading, sp_altitude, sp_speed


cdef class World:
    cdef readonly object scenario
    cdef public double dt, time, score, target_east, target_north
    cdef public list ground, air, threats, blues, search_points
    cdef public object rng, outcome
    cdef public bint detected, classified, reported
    cdef object _init_args  # World(...)'s arguments, for pickling
    # the scenario's numbers, read once as C values
    cdef double _min_alt, _max_alt, _min_speed, _max_speed, _time_limit
    cdef double _cruise_burn, _bingo_margin, _reserve
    cdef double _home_e, _home_n, _home_radius, _comms_range, _transmit_need
    cdef double _area_e, _area_n, _area_radius
    cdef double _fov, _detect_range, _classify_range, _wide_dwell_rate, _dwell_need
    cdef double _capture_radius
    cdef double[::1] _route, _search  # flat rows: (east, north, altitude), (east, north)
    cdef Py_ssize_t _n_route, _n_search
    cdef double _w_detected, _w_classified, _w_reported, _w_returned, _w_aborted
    cdef double _w_exposure, _exposure_scale, _l1, _l2, _l3, _w_fuel, _w_time

    cpdef double step_behaviour(self, int manoeuvre, int sensor, int comms)
    cdef double _advance(self, object red_commands)
    cdef void _guide(self, Blue b)
    cdef double _level(self, Blue b)
    cdef void _toward(self, Blue b, double e, double n, double altitude)
    cdef void _hold_course(self, Blue b)
    cdef void _search_area(self, Blue b)
    cdef void _orbit_target(self, Blue b)
    cdef void _evade_threat(self, Blue b)
    cdef void _avoid_threat_zone(self, Blue b)
    cdef void _mission(self, Blue b, bint transmit)
    cdef void _threats(self, Blue b)
    cdef bint _passed(self, Blue b, double e, double n)
    cdef void _advance_waypoints(self, Blue b)
    cdef void _sense(self, Blue b)
    cdef double _score(self)
