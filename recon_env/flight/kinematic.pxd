# C declarations of the kinematic flight model, cimported by recon_env.world (see kinematic.py).

cdef class KinematicFlightModel:
    cdef public double physics_hz
    cdef public object envelope
    cdef public object fault
    # the aircraft state (AircraftState's fields), read by the world as C doubles
    cdef public double east, north, altitude, heading, speed, fuel_kg, bank, pitch, climb_rate
    # the envelope, read once as C values
    cdef double[::1] _burn, _turn_burn, _climb_burn, _accel_burn, _credit
    cdef double _min_speed, _max_speed, _g_tan_bank, _k_heading, _k_altitude, _k_speed
    cdef double _min_climb, _max_climb, _min_accel, _max_accel
    cdef double _alt_step, _speed_min, _speed_step, _idle
    cdef Py_ssize_t _cols, _top_row
    cdef double _duration
    cdef Py_ssize_t _steps

    cpdef void fly(self, double heading, double altitude, double speed, double duration)
