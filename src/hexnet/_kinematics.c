/* hexnet._kinematics: the kinematic world's two hot kernels in C, bit for bit the Python ones.
 *
 * ArticulatedLeg.ik and KinematicWorld._fit (src/hexnet/kinematics.py) are the definitions; this
 * file repeats their arithmetic operation for operation (same order, same libm functions, no
 * contraction into fused multiply-adds: built with -ffp-contract=off), so a walk's trace is the
 * same bytes with or without it. tests/unit/test_native_kinematics.py holds the two to each other
 * on random inputs; change both or neither. Setting HEXNET_PURE_PYTHON=1 makes hexnet ignore this
 * module, and a machine without a C compiler installs hexnet without it.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

static PyObject *hypot_fn; /* math.hypot itself: CPython's own algorithm, not libm's hypot */

/* CPython's m_atan2 (Modules/mathmodule.c): libm's atan2 with the special values pinned down. */
static double
m_atan2(double y, double x)
{
    if (isnan(x) || isnan(y))
        return NAN;
    if (isinf(y)) {
        if (isinf(x)) {
            if (copysign(1., x) == 1.)
                return copysign(0.25 * M_PI, y);
            return copysign(0.75 * M_PI, y);
        }
        return copysign(0.5 * M_PI, y);
    }
    if (isinf(x) || y == 0.) {
        if (copysign(1., x) == 1.)
            return y;
        return copysign(M_PI, y);
    }
    return atan2(y, x);
}

static int
py_hypot(double a, double b, double *out)
{
    PyObject *args[2];
    args[0] = PyFloat_FromDouble(a);
    args[1] = PyFloat_FromDouble(b);
    if (args[0] == NULL || args[1] == NULL) {
        Py_XDECREF(args[0]);
        Py_XDECREF(args[1]);
        return -1;
    }
    PyObject *r = PyObject_Vectorcall(hypot_fn, args, 2, NULL);
    Py_DECREF(args[0]);
    Py_DECREF(args[1]);
    if (r == NULL)
        return -1;
    *out = PyFloat_AsDouble(r);
    Py_DECREF(r);
    return (*out == -1.0 && PyErr_Occurred()) ? -1 : 0;
}

/* -- Leg: ArticulatedLeg.ik ------------------------------------------------------------------ */

typedef struct {
    PyObject_HEAD
    double s, hx, hy, coxa, ff_tt, two_ft, klo, khi, hlo, hhi, femur, tibia;
    double tol[6]; /* the limits widened by the rounding tolerance, as ArticulatedLeg._tol */
    double ylo, yhi, eps;
} Leg;

static int
Leg_init(Leg *self, PyObject *args, PyObject *kwds)
{
    /* Leg(ik, tol, ylo, yhi, eps): ArticulatedLeg's _ik and _tol tuples, its yaw range and _TOL. */
    PyObject *ik, *tol;
    if (!PyArg_ParseTuple(args, "O!O!ddd", &PyTuple_Type, &ik, &PyTuple_Type, &tol, &self->ylo, &self->yhi,
                          &self->eps))
        return -1;
    if (PyTuple_GET_SIZE(ik) != 12 || PyTuple_GET_SIZE(tol) != 6) {
        PyErr_SetString(PyExc_ValueError, "Leg(ik, tol, ...): ik has 12 numbers, tol 6");
        return -1;
    }
    double *dst[12] = {&self->s, &self->hx, &self->hy, &self->coxa, &self->ff_tt, &self->two_ft, &self->klo,
                       &self->khi, &self->hlo, &self->hhi, &self->femur, &self->tibia};
    for (int i = 0; i < 12; i++) {
        *dst[i] = PyFloat_AsDouble(PyTuple_GET_ITEM(ik, i));
        if (*dst[i] == -1.0 && PyErr_Occurred())
            return -1;
    }
    for (int i = 0; i < 6; i++) {
        self->tol[i] = PyFloat_AsDouble(PyTuple_GET_ITEM(tol, i));
        if (self->tol[i] == -1.0 && PyErr_Occurred())
            return -1;
    }
    return 0;
}

static PyObject *
Leg_ik(Leg *self, PyObject *foot)
{
    PyObject *seq = PySequence_Fast(foot, "a foot position is a sequence of three numbers");
    if (seq == NULL)
        return NULL;
    if (PySequence_Fast_GET_SIZE(seq) != 3) {
        Py_DECREF(seq);
        PyErr_SetString(PyExc_ValueError, "a foot position has three coordinates");
        return NULL;
    }
    PyObject **items = PySequence_Fast_ITEMS(seq);
    double c[3];
    for (int i = 0; i < 3; i++) {
        c[i] = PyFloat_AsDouble(items[i]);
        if (c[i] == -1.0 && PyErr_Occurred()) {
            Py_DECREF(seq);
            return NULL;
        }
    }
    Py_DECREF(seq);
    double fx = c[0], fy = c[1], z = c[2];
    const double s = self->s, coxa = self->coxa, klo = self->klo, khi = self->khi, hlo = self->hlo,
                 hhi = self->hhi, femur = self->femur, tibia = self->tibia;
    const double *tol = self->tol;
    double dx = fx - self->hx;
    double dy = fy - self->hy;
    int ok = 1;
    double q1 = m_atan2(-s * dx, s * dy);
    double r;
    if (py_hypot(dx, dy, &r) < 0)
        return NULL;
    if (q1 > M_PI / 2) {
        q1 -= M_PI;
        r = -r;
    }
    else if (q1 < -(M_PI / 2)) {
        q1 += M_PI;
        r = -r;
    }
    if (q1 < tol[0] || q1 > tol[1]) {
        ok = 0;
        q1 = q1 < self->ylo ? self->ylo : self->yhi;
        r = s * (dy * cos(q1) - dx * sin(q1));
    }
    double u = r - coxa;
    double d2 = u * u + z * z;
    double c3 = (d2 - self->ff_tt) / self->two_ft;
    if (c3 > 1.0) {
        if (c3 > 1.0 + self->eps)
            ok = 0;
        c3 = 1.0;
    }
    else if (c3 < -1.0) {
        if (c3 < -1.0 - self->eps)
            ok = 0;
        c3 = -1.0;
    }
    double q3 = acos(c3);
    if (q3 < klo) {
        if (q3 < tol[2])
            ok = 0;
        q3 = klo;
    }
    else if (q3 > khi) {
        if (q3 > tol[3])
            ok = 0;
        q3 = khi;
    }
    double q2 = m_atan2(z, u) + m_atan2(tibia * sin(q3), femur + tibia * cos(q3));
    if (q2 > M_PI)
        q2 -= 2 * M_PI;
    if (q2 < hlo) {
        if (q2 < tol[4])
            ok = 0;
        q2 = hlo;
    }
    else if (q2 > hhi) {
        if (q2 > tol[5])
            ok = 0;
        q2 = hhi;
    }
    PyObject *joints = Py_BuildValue("(ddd)", q1, q2, q3);
    if (joints == NULL)
        return NULL;
    PyObject *out = PyTuple_Pack(2, joints, ok ? Py_True : Py_False);
    Py_DECREF(joints);
    return out;
}

static PyMethodDef Leg_methods[] = {
    {"ik", (PyCFunction)Leg_ik, METH_O, "ik(foot) -> ((yaw, hip, knee), reachable): ArticulatedLeg.ik's result."},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject LegType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "hexnet._kinematics.Leg",
    .tp_doc = "One articulated leg's inverse kinematics (ArticulatedLeg.ik, in C).",
    .tp_basicsize = sizeof(Leg),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Leg_init,
    .tp_methods = Leg_methods,
};

/* -- feet: the body-frame feet and their joints (KinematicWorld._update_joints, _move_body's trial) -- */

/* solve(fb) for one leg: the C Leg directly when ``solve`` is its bound ik, else a Python call. */
static PyObject *
call_solve(PyObject *solve, PyObject *fb)
{
    if (PyCFunction_Check(solve)) {
        PyObject *self = PyCFunction_GET_SELF(solve);
        if (self != NULL && Py_IS_TYPE(self, &LegType))
            return Leg_ik((Leg *)self, fb);
    }
    return PyObject_CallOneArg(solve, fb);
}

/* Leg i's body-frame foot, joints and reach in the pose (r, X, Y, Z), through its cache entry
   jcache[i] = (fb, joints, ok): new references in *fb, *q, *ok. */
static int
solve_foot(Py_ssize_t i, const double r[8], double X, double Y, double Z, PyObject *lfx, PyObject *lfy,
           PyObject *lfz, PyObject *jcache, PyObject *solves, PyObject **fb, PyObject **q, PyObject **ok)
{
    double x = PyFloat_AsDouble(PyList_GET_ITEM(lfx, i));
    if (x == -1.0 && PyErr_Occurred())
        return -1;
    double y = PyFloat_AsDouble(PyList_GET_ITEM(lfy, i));
    if (y == -1.0 && PyErr_Occurred())
        return -1;
    double z = PyFloat_AsDouble(PyList_GET_ITEM(lfz, i));
    if (z == -1.0 && PyErr_Occurred())
        return -1;
    double dx = x - X, dy = y - Y, dz = z - Z;
    /* r = (r00, r01, r02, r11, r12, r20, r21, r22) */
    double b0 = r[0] * dx + r[5] * dz;
    double b1 = r[1] * dx + r[3] * dy + r[6] * dz;
    double b2 = r[2] * dx + r[4] * dy + r[7] * dz;
    PyObject *c = PyList_GET_ITEM(jcache, i);
    if (c != Py_None && PyTuple_Check(c) && PyTuple_GET_SIZE(c) == 3) {
        PyObject *cf = PyTuple_GET_ITEM(c, 0);
        if (PyTuple_Check(cf) && PyTuple_GET_SIZE(cf) == 3 && PyFloat_Check(PyTuple_GET_ITEM(cf, 0))
                && PyFloat_Check(PyTuple_GET_ITEM(cf, 1)) && PyFloat_Check(PyTuple_GET_ITEM(cf, 2))
                && PyFloat_AS_DOUBLE(PyTuple_GET_ITEM(cf, 0)) == b0 && PyFloat_AS_DOUBLE(PyTuple_GET_ITEM(cf, 1)) == b1
                && PyFloat_AS_DOUBLE(PyTuple_GET_ITEM(cf, 2)) == b2) {
            *fb = Py_BuildValue("(ddd)", b0, b1, b2);
            if (*fb == NULL)
                return -1;
            *q = Py_NewRef(PyTuple_GET_ITEM(c, 1));
            *ok = Py_NewRef(PyTuple_GET_ITEM(c, 2));
            return 0;
        }
    }
    *fb = Py_BuildValue("(ddd)", b0, b1, b2);
    if (*fb == NULL)
        return -1;
    PyObject *res = call_solve(PyList_GET_ITEM(solves, i), *fb);
    if (res == NULL || !PyTuple_Check(res) || PyTuple_GET_SIZE(res) != 2) {
        if (res != NULL) {
            Py_DECREF(res);
            PyErr_SetString(PyExc_TypeError, "a leg's solve returns (joints, reachable)");
        }
        Py_CLEAR(*fb);
        return -1;
    }
    *q = Py_NewRef(PyTuple_GET_ITEM(res, 0));
    *ok = Py_NewRef(PyTuple_GET_ITEM(res, 1));
    Py_DECREF(res);
    PyObject *entry = PyTuple_Pack(3, *fb, *q, *ok);
    if (entry == NULL || PyList_SetItem(jcache, i, entry) < 0) { /* PyList_SetItem steals entry */
        Py_CLEAR(*fb);
        Py_CLEAR(*q);
        Py_CLEAR(*ok);
        return -1;
    }
    return 0;
}

static int
unpack_pose(PyObject *const *args, double r[8], double *X, double *Y, double *Z)
{
    PyObject *rt = args[1];
    if (!PyTuple_Check(rt) || PyTuple_GET_SIZE(rt) != 8) {
        PyErr_SetString(PyExc_TypeError, "the rotation is a tuple of 8 numbers");
        return -1;
    }
    for (int k = 0; k < 8; k++) {
        r[k] = PyFloat_AsDouble(PyTuple_GET_ITEM(rt, k));
        if (r[k] == -1.0 && PyErr_Occurred())
            return -1;
    }
    *X = PyFloat_AsDouble(args[2]);
    *Y = PyFloat_AsDouble(args[3]);
    *Z = PyFloat_AsDouble(args[4]);
    if (PyErr_Occurred())
        return -1;
    for (int k = 5; k < 9; k++)
        if (!PyList_Check(args[k])) {
            PyErr_SetString(PyExc_TypeError, "feet, cache and solvers are lists");
            return -1;
        }
    return 0;
}

static PyObject *
feet(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    /* feet(legs, r, X, Y, Z, fx, fy, fz, jcache, solves, out): each leg's (fb, joints, ok) in the pose;
       out None: returned as a list of (leg, fb, joints, ok) (_move_body's trial); out (foot_b, joints,
       reach): written there (_update_joints). Either way jcache is kept as the Python does. */
    if (nargs != 11) {
        PyErr_SetString(PyExc_TypeError, "feet takes 11 arguments");
        return NULL;
    }
    double r[8], X, Y, Z;
    if (unpack_pose(args, r, &X, &Y, &Z) < 0)
        return NULL;
    PyObject *lfx = args[5], *lfy = args[6], *lfz = args[7], *jcache = args[8], *solves = args[9], *out = args[10];
    PyObject *dst[3] = {NULL, NULL, NULL};
    if (out != Py_None) {
        if (!PyTuple_Check(out) || PyTuple_GET_SIZE(out) != 3) {
            PyErr_SetString(PyExc_TypeError, "out is None or (foot_b, joints, reach)");
            return NULL;
        }
        for (int k = 0; k < 3; k++) {
            dst[k] = PyTuple_GET_ITEM(out, k);
            if (!PyList_Check(dst[k])) {
                PyErr_SetString(PyExc_TypeError, "out holds three lists");
                return NULL;
            }
        }
    }
    PyObject *seq = PySequence_Fast(args[0], "legs is a sequence of leg indices");
    if (seq == NULL)
        return NULL;
    Py_ssize_t n = PySequence_Fast_GET_SIZE(seq), size = PyList_GET_SIZE(lfx);
    PyObject *result = out == Py_None ? PyList_New(n) : NULL;
    if (out == Py_None && result == NULL) {
        Py_DECREF(seq);
        return NULL;
    }
    for (Py_ssize_t k = 0; k < n; k++) {
        PyObject *item = PySequence_Fast_GET_ITEM(seq, k);
        Py_ssize_t i = PyLong_AsSsize_t(item);
        if (i == -1 && PyErr_Occurred())
            goto fail;
        if (i < 0 || i >= size || i >= PyList_GET_SIZE(lfy) || i >= PyList_GET_SIZE(lfz)
                || i >= PyList_GET_SIZE(jcache) || i >= PyList_GET_SIZE(solves)
                || (dst[0] != NULL && (i >= PyList_GET_SIZE(dst[0]) || i >= PyList_GET_SIZE(dst[1])
                                       || i >= PyList_GET_SIZE(dst[2])))) {
            PyErr_SetString(PyExc_IndexError, "feet: no such leg");
            goto fail;
        }
        PyObject *fb, *q, *ok;
        if (solve_foot(i, r, X, Y, Z, lfx, lfy, lfz, jcache, solves, &fb, &q, &ok) < 0)
            goto fail;
        if (result != NULL) {
            PyObject *row = PyTuple_Pack(4, item, fb, q, ok);
            Py_DECREF(fb);
            Py_DECREF(q);
            Py_DECREF(ok);
            if (row == NULL)
                goto fail;
            PyList_SET_ITEM(result, k, row);
        }
        else {
            PyList_SetItem(dst[0], i, fb); /* steal the references */
            PyList_SetItem(dst[1], i, q);
            PyList_SetItem(dst[2], i, ok);
        }
    }
    Py_DECREF(seq);
    if (result != NULL)
        return result;
    Py_RETURN_NONE;
fail:
    Py_DECREF(seq);
    Py_XDECREF(result);
    return NULL;
}

/* -- fit: KinematicWorld._fit without the gaps ----------------------------------------------- */

static int
inverse3(double a11, double a12, double a13, double a22, double a23, double a33, double out[6])
{
    double c11 = a22 * a33 - a23 * a23;
    double c12 = a13 * a23 - a12 * a33;
    double c13 = a12 * a23 - a13 * a22;
    double det = a11 * c11 + a12 * c12 + a13 * c13;
    if (fabs(det) <= 1e-9 * (fabs(a11 * a22 * a33) + 1e-300))
        return 0;
    double inv = 1.0 / det;
    out[0] = c11 * inv;
    out[1] = c12 * inv;
    out[2] = c13 * inv;
    out[3] = (a11 * a33 - a13 * a13) * inv;
    out[4] = (a12 * a13 - a11 * a23) * inv;
    out[5] = (a11 * a22 - a12 * a12) * inv;
    return 1;
}

#define MAX_FEET 64

static PyObject *
fit(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    /* fit(support, fx, fy, fz, targets, X, Y, Z, roll, pitch, cr, sr, cp, sp, settled)
       -> (Z, roll, pitch, determined): KinematicWorld._fit(support, gaps=False). */
    if (nargs != 15) {
        PyErr_SetString(PyExc_TypeError, "fit takes 15 arguments");
        return NULL;
    }
    PyObject *support = args[0], *lfx = args[1], *lfy = args[2], *lfz = args[3], *targets = args[4];
    if (!PyList_Check(support) || !PyList_Check(lfx) || !PyList_Check(lfy) || !PyList_Check(lfz)
            || !PyList_Check(targets)) {
        PyErr_SetString(PyExc_TypeError, "fit: support, feet and targets are lists");
        return NULL;
    }
    double v[10];
    for (int i = 0; i < 10; i++) {
        v[i] = PyFloat_AsDouble(args[5 + i]);
        if (v[i] == -1.0 && PyErr_Occurred())
            return NULL;
    }
    double X = v[0], Y = v[1], Z = v[2], roll = v[3], pitch = v[4], cr = v[5], sr = v[6], cp = v[7], sp = v[8];
    double settled = v[9];
    Py_ssize_t n = PyList_GET_SIZE(support);
    if (n < 1 || n > MAX_FEET) {
        PyErr_SetString(PyExc_ValueError, "fit: between 1 and 64 planted feet");
        return NULL;
    }
    double fdx[MAX_FEET], fdy[MAX_FEET], fz[MAX_FEET], ftz[MAX_FEET];
    Py_ssize_t legs = PyList_GET_SIZE(lfx);
    for (Py_ssize_t k = 0; k < n; k++) {
        Py_ssize_t i = PyLong_AsSsize_t(PyList_GET_ITEM(support, k));
        if (i == -1 && PyErr_Occurred())
            return NULL;
        if (i < 0 || i >= legs || i >= PyList_GET_SIZE(lfy) || i >= PyList_GET_SIZE(lfz)
                || i >= PyList_GET_SIZE(targets)) {
            PyErr_SetString(PyExc_IndexError, "fit: a planted leg without a foot");
            return NULL;
        }
        PyObject *t = PyList_GET_ITEM(targets, i);
        PyObject *tz = PySequence_GetItem(t, 2);
        if (tz == NULL)
            return NULL;
        double w[4];
        PyObject *src[4] = {PyList_GET_ITEM(lfx, i), PyList_GET_ITEM(lfy, i), PyList_GET_ITEM(lfz, i), tz};
        for (int j = 0; j < 4; j++) {
            w[j] = PyFloat_AsDouble(src[j]);
            if (w[j] == -1.0 && PyErr_Occurred()) {
                Py_DECREF(tz);
                return NULL;
            }
        }
        Py_DECREF(tz);
        fdx[k] = w[0] - X;
        fdy[k] = w[1] - Y;
        fz[k] = w[2];
        ftz[k] = w[3];
    }
    int full = n >= 3, have_inv = 0;
    double inv[6];
    for (int it = 0; it < 4; it++) {
        if (it) {
            cr = cos(roll);
            sr = sin(roll);
            cp = cos(pitch);
            sp = sin(pitch);
        }
        double a11 = 0.0, a12 = 0.0, a13 = 0.0, a22 = 0.0, a23 = 0.0, a33 = 0.0, b1 = 0.0, b2 = 0.0, b3 = 0.0;
        double spcr = sp * cr, cpcr = cp * cr, cpsr = cp * sr, spsr = sp * sr;
        double jz = -cpcr;
        double jzjz = jz * jz;
        for (Py_ssize_t k = 0; k < n; k++) {
            double dx = fdx[k], dy = fdy[k];
            double dz = fz[k] - Z;
            double f = spcr * dx - sr * dy + cpcr * dz - ftz[k];
            double jr = -spsr * dx - cr * dy - cpsr * dz;
            double jp = cpcr * dx - spcr * dz;
            a11 += jzjz;
            a12 += jz * jr;
            a13 += jz * jp;
            a22 += jr * jr;
            a23 += jr * jp;
            a33 += jp * jp;
            b1 -= jz * f;
            b2 -= jr * f;
            b3 -= jp * f;
        }
        have_inv = full ? inverse3(a11, a12, a13, a22, a23, a33, inv) : 0;
        double dz_, dr, dp;
        if (!have_inv) {
            dz_ = b1 / a11;
            dr = 0.0;
            dp = 0.0;
        }
        else {
            dz_ = inv[0] * b1 + inv[1] * b2 + inv[2] * b3;
            dr = inv[1] * b1 + inv[3] * b2 + inv[4] * b3;
            dp = inv[2] * b1 + inv[4] * b2 + inv[5] * b3;
        }
        if ((fabs(dz_) < 1e-12 && fabs(dr) < 1e-12 && fabs(dp) < 1e-12) || it == 3)
            break;
        Z += dz_;
        roll += dr;
        pitch += dp;
        if (it && fabs(dz_) < settled && fabs(dr) < settled && fabs(dp) < settled)
            break;
    }
    return Py_BuildValue("(dddO)", Z, roll, pitch, have_inv ? Py_True : Py_False);
}

/* -- statics: geometry.edges_margin and KinematicWorld._share ----------------------------------- */

static PyObject *
edges_margin(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    /* edges_margin(px, py, edges) -> geometry.edges_margin((px, py), edges) */
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "edges_margin(px, py, edges)");
        return NULL;
    }
    double px = PyFloat_AsDouble(args[0]);
    if (px == -1.0 && PyErr_Occurred())
        return NULL;
    double py = PyFloat_AsDouble(args[1]);
    if (py == -1.0 && PyErr_Occurred())
        return NULL;
    PyObject *seq = PySequence_Fast(args[2], "edges is a sequence of (ax, ay, dx, dy, length2)");
    if (seq == NULL)
        return NULL;
    int inside = 1;
    double best = INFINITY;
    for (Py_ssize_t k = 0; k < PySequence_Fast_GET_SIZE(seq); k++) {
        PyObject *edge = PySequence_Fast_GET_ITEM(seq, k);
        if (!PyTuple_Check(edge) || PyTuple_GET_SIZE(edge) != 5) {
            Py_DECREF(seq);
            PyErr_SetString(PyExc_TypeError, "an edge is (ax, ay, dx, dy, length2)");
            return NULL;
        }
        double e[5];
        for (int j = 0; j < 5; j++) {
            e[j] = PyFloat_AsDouble(PyTuple_GET_ITEM(edge, j));
            if (e[j] == -1.0 && PyErr_Occurred()) {
                Py_DECREF(seq);
                return NULL;
            }
        }
        double ux = px - e[0], uy = py - e[1], dx = e[2], dy = e[3], length2 = e[4];
        if (dx * uy - dy * ux < 0)
            inside = 0;
        double t;
        if (length2 == 0)
            t = 0.0;
        else {
            double v = (ux * dx + uy * dy) / length2;
            v = v < 1.0 ? v : 1.0;  /* min(1.0, v) */
            t = v > 0.0 ? v : 0.0;  /* max(0.0, v) */
        }
        double d;
        if (py_hypot(ux - t * dx, uy - t * dy, &d) < 0) {
            Py_DECREF(seq);
            return NULL;
        }
        if (d < best)
            best = d;
    }
    Py_DECREF(seq);
    return PyFloat_FromDouble(inside ? best : -best);
}

static PyObject *
share(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    /* share(feet, cx, cy, w) -> KinematicWorld._share(feet) with the CoG (cx, cy) and weight w */
    if (nargs != 4) {
        PyErr_SetString(PyExc_TypeError, "share(feet, cx, cy, w)");
        return NULL;
    }
    double cx = PyFloat_AsDouble(args[1]), cy = PyFloat_AsDouble(args[2]), w = PyFloat_AsDouble(args[3]);
    if (PyErr_Occurred())
        return NULL;
    PyObject *seq = PySequence_Fast(args[0], "feet is a sequence of (x, y)");
    if (seq == NULL)
        return NULL;
    Py_ssize_t k = PySequence_Fast_GET_SIZE(seq);
    if (k < 1 || k > MAX_FEET) {
        Py_DECREF(seq);
        PyErr_SetString(PyExc_ValueError, "share: between 1 and 64 feet");
        return NULL;
    }
    double fx[MAX_FEET], fy[MAX_FEET], out[MAX_FEET];
    for (Py_ssize_t i = 0; i < k; i++) {
        PyObject *f = PySequence_Fast_GET_ITEM(seq, i);
        if (!PyTuple_Check(f) || PyTuple_GET_SIZE(f) != 2) {
            Py_DECREF(seq);
            PyErr_SetString(PyExc_TypeError, "a foot is (x, y)");
            return NULL;
        }
        fx[i] = PyFloat_AsDouble(PyTuple_GET_ITEM(f, 0));
        fy[i] = PyFloat_AsDouble(PyTuple_GET_ITEM(f, 1));
        if (PyErr_Occurred()) {
            Py_DECREF(seq);
            return NULL;
        }
    }
    Py_DECREF(seq);
    int done = 0;
    if (k >= 3) {
        double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0, inv[6];
        for (Py_ssize_t i = 0; i < k; i++) {
            double dx = fx[i] - cx, dy = fy[i] - cy;
            sx += dx;
            sy += dy;
            sxx += dx * dx;
            sxy += dx * dy;
            syy += dy * dy;
        }
        if (inverse3((double)k, sx, sy, sxx, sxy, syy, inv)) {
            double l0 = w * inv[0], l1 = w * inv[1], l2 = w * inv[2], total = 0.0;
            for (Py_ssize_t i = 0; i < k; i++) {
                double v = l0 + l1 * (fx[i] - cx) + l2 * (fy[i] - cy);
                out[i] = v > 0.0 ? v : 0.0;  /* max(0.0, v) */
                total += out[i];
            }
            if (total > 0) {
                for (Py_ssize_t i = 0; i < k; i++)
                    out[i] = out[i] * w / total;
                done = 1;
            }
        }
    }
    if (!done)
        for (Py_ssize_t i = 0; i < k; i++)
            out[i] = w / (double)k;
    PyObject *list = PyList_New(k);
    if (list == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < k; i++) {
        PyObject *v = PyFloat_FromDouble(out[i]);
        if (v == NULL) {
            Py_DECREF(list);
            return NULL;
        }
        PyList_SET_ITEM(list, i, v);
    }
    return list;
}

static PyMethodDef module_methods[] = {
    {"edges_margin", (PyCFunction)(void (*)(void))edges_margin, METH_FASTCALL,
     "edges_margin(px, py, edges) -> hexnet.geometry.edges_margin((px, py), edges)."},
    {"share", (PyCFunction)(void (*)(void))share, METH_FASTCALL,
     "share(feet, cx, cy, w) -> KinematicWorld._share's forces."},
    {"feet", (PyCFunction)(void (*)(void))feet, METH_FASTCALL,
     "feet(legs, r, X, Y, Z, fx, fy, fz, jcache, solves, out): KinematicWorld._update_joints (out = (foot_b, "
     "joints, reach)) or _move_body's trial (out None: a list of (leg, fb, joints, ok))."},
    {"fit", (PyCFunction)(void (*)(void))fit, METH_FASTCALL,
     "fit(support, fx, fy, fz, targets, X, Y, Z, roll, pitch, cr, sr, cp, sp, settled) -> (Z, roll, pitch, "
     "determined): KinematicWorld._fit without the gaps."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef moduledef = {
    PyModuleDef_HEAD_INIT, "hexnet._kinematics",
    "The kinematic world's inverse kinematics and posture fit in C, bit for bit the Python ones.", -1,
    module_methods,
};

PyMODINIT_FUNC
PyInit__kinematics(void)
{
    if (PyType_Ready(&LegType) < 0)
        return NULL;
    PyObject *math = PyImport_ImportModule("math");
    if (math == NULL)
        return NULL;
    hypot_fn = PyObject_GetAttrString(math, "hypot");
    Py_DECREF(math);
    if (hypot_fn == NULL)
        return NULL;
    PyObject *m = PyModule_Create(&moduledef);
    if (m == NULL)
        return NULL;
    Py_INCREF(&LegType);
    if (PyModule_AddObject(m, "Leg", (PyObject *)&LegType) < 0) {
        Py_DECREF(&LegType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
