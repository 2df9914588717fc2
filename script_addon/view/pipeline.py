"""The viewing state of a Script program and its matrices (Core-style synthetic camera).

A :class:`Viewing` holds what the viewing built-ins set:

- the camera frame: ``eye`` (viewpoint), ``forward`` (unit viewing direction, from
  the eye into the scene; the Core *view normal* is ``-forward``) and ``up`` (unit,
  orthogonal to ``forward``); ``right = forward x up``;
- the viewing pyramid: ``near`` and ``far`` distances along ``forward`` and the
  window as *tangent extents* ``(tl, tr, tb, tt)``: the window cut at unit distance
  in front of the eye (x to the right, y up). ``perspective`` sets a centred window,
  ``window`` an explicit one given on the near plane;
- the viewport in display coordinates (0..640 x 0..480, origin bottom left), or
  ``None`` for the default: the largest rectangle with the window's aspect, centred
  on the display (the whole display for the default 4:3 window);
- the backface flag.

The world is z-up, like Blender's. Eye coordinates follow OpenGL: x right, y up,
the eye looks down -z. Clip coordinates: ``-w <= x, y, z <= w`` inside the view
volume, ``w`` = distance in front of the eye. All functions are vectorised with
numpy; nothing here imports bpy or mathutils.

Defaults (``initview()``, also the state of a new ``Viewing``): ``lookat(0, 0, 10,
0, 0, 0, 0)`` (a top view: world +x to the right, +y up on the display) and
``perspective(PI/4, 4/3, 1, 1e5)``, default viewport, backface culling off.
"""

from __future__ import annotations

import copy
import math

import numpy as np

from ..errors import ScriptRuntimeError

DISPLAY_WIDTH = 640.0
DISPLAY_HEIGHT = 480.0

DEFAULT_EYE = (0.0, 0.0, 10.0)
DEFAULT_REF = (0.0, 0.0, 0.0)
DEFAULT_FOV = math.pi / 4
DEFAULT_ASPECT = 4.0 / 3.0
DEFAULT_NEAR = 1.0
DEFAULT_FAR = 1e5

_EPS = 1e-12
_Z = np.array([0.0, 0.0, 1.0])


def _vec(name, *xs):
    v = np.array([float(x) for x in xs], dtype=float)
    if not np.all(np.isfinite(v)):
        raise ScriptRuntimeError(f"{name}: arguments must be finite numbers")
    return v


def _unit(v):
    return v / np.linalg.norm(v)


def _roll(forward, up, roll):
    """Rotate ``up`` by ``roll`` radians right-handed about the view normal (-forward).

    Seen by the viewer the camera's up turns counter-clockwise, so the picture
    turns clockwise: ``roll = PI/2`` puts the former top of the picture on its right.
    """
    if roll == 0.0:
        return up
    right = np.cross(forward, up)
    return _unit(up * math.cos(roll) - right * math.sin(roll))


def view_of(rt):
    """The viewing state of the runtime ``rt``, created with the defaults if missing."""
    view = getattr(rt, "view", None)
    if view is None:
        view = Viewing()
        rt.view = view
    return view


class Viewing:
    """The synthetic camera, its window and viewport; see the module docstring."""

    def __init__(self):
        self.reset()

    # ----------------------------------------------------------------- state

    def reset(self):
        """``initview()``: every viewing parameter back to its default."""
        self.backface = False
        self.viewport = None
        self.perspective(DEFAULT_FOV, DEFAULT_ASPECT, DEFAULT_NEAR, DEFAULT_FAR)
        self.lookat(*DEFAULT_EYE, *DEFAULT_REF, 0.0)

    def copy(self) -> "Viewing":
        """An independent copy (the runtime snapshots the viewing state)."""
        return copy.deepcopy(self)

    def __eq__(self, other):
        if not isinstance(other, Viewing):
            return NotImplemented
        return (np.array_equal(self.eye, other.eye)
                and np.array_equal(self.forward, other.forward)
                and np.array_equal(self.up, other.up)
                and self.window_tangents == other.window_tangents
                and (self.near, self.far, self.viewport, self.backface)
                == (other.near, other.far, other.viewport, other.backface))

    __hash__ = None

    # ------------------------------------------------------- camera position

    def _set_frame(self, eye, forward, up):
        self.eye = np.asarray(eye, dtype=float)
        self.forward = _unit(np.asarray(forward, dtype=float))
        self.up = _unit(np.asarray(up, dtype=float))

    def lookat(self, vx, vy, vz, rx, ry, rz, roll):
        """Viewpoint (vx,vy,vz) looking at (rx,ry,rz); up = world +z rolled by ``roll``.

        World +z is projected onto the plane perpendicular to the viewing direction.
        Looking straight down or up (where that projection vanishes) the picture
        keeps world +x to the right before the roll (up = +y looking down, -y up).
        """
        eye = _vec("lookat", vx, vy, vz)
        ref = _vec("lookat", rx, ry, rz)
        roll = float(_vec("lookat", roll)[0])
        d = ref - eye
        if np.linalg.norm(d) <= _EPS * max(1.0, np.abs(eye).max()):
            raise ScriptRuntimeError(
                "lookat: the viewpoint and the reference point are the same point")
        f = _unit(d)
        up = _Z - f * f[2]
        if np.linalg.norm(up) < 1e-9:
            up = np.array([0.0, -math.copysign(1.0, f[2]), 0.0])
        up = _unit(up - f * np.dot(up, f))
        self._set_frame(eye, f, _roll(f, up, roll))

    def polarview(self, vx, vy, vz, azimuth, pitch, roll):
        """Viewpoint (vx,vy,vz); viewing direction from ``azimuth`` and ``pitch``.

        ``azimuth`` turns about world +z from +x towards +y, ``pitch`` is the
        elevation of the viewing direction above the xy plane (negative looks down,
        -PI/2 straight down); up is the direction of increasing pitch (world +z
        when level), then rolled like ``lookat``. For |pitch| < PI/2 this equals
        ``lookat(v, v + d, roll)`` with ``d = (cos p cos a, cos p sin a, sin p)``;
        it stays well defined straight up and down (up then points along azimuth).
        """
        eye = _vec("polarview", vx, vy, vz)
        a, p, r = (float(x) for x in _vec("polarview", azimuth, pitch, roll))
        cp, sp, ca, sa = math.cos(p), math.sin(p), math.cos(a), math.sin(a)
        f = np.array([cp * ca, cp * sa, sp])
        up = np.array([-sp * ca, -sp * sa, cp])
        f = _unit(f)
        up = _unit(up - f * np.dot(up, f))
        self._set_frame(eye, f, _roll(f, up, r))

    def camera(self, rx, ry, rz, nx, ny, nz, ux, uy, uz, deye):
        """Core camera: reference point, view normal (towards the viewer), view up.

        The viewpoint is ``ref + deye * unit(n)``; the camera looks along ``-n``;
        the view up is projected onto the view plane (perpendicular to ``n``).
        """
        ref = _vec("camera", rx, ry, rz)
        n = _vec("camera", nx, ny, nz)
        u = _vec("camera", ux, uy, uz)
        deye = float(_vec("camera", deye)[0])
        if np.linalg.norm(n) <= _EPS:
            raise ScriptRuntimeError("camera: the view normal is the zero vector")
        n = _unit(n)
        up = u - n * np.dot(u, n)
        if np.linalg.norm(u) <= _EPS or np.linalg.norm(up) <= 1e-9 * np.linalg.norm(u):
            raise ScriptRuntimeError(
                "camera: the view up vector is zero or parallel to the view normal")
        self._set_frame(ref + deye * n, -n, up)

    # ------------------------------------------------------ viewing pyramid

    def perspective(self, fov, aspect, near, far):
        """Centred window: ``fov`` = full horizontal angle, ``aspect`` = width/height."""
        fov, aspect, near, far = (float(x) for x in
                                  _vec("perspective", fov, aspect, near, far))
        if not 0.0 < fov < math.pi:
            raise ScriptRuntimeError(
                f"perspective: the field of view must be between 0 and PI radians, "
                f"not {fov:g}")
        if aspect <= 0.0:
            raise ScriptRuntimeError(
                f"perspective: the aspect ratio must be positive, not {aspect:g}")
        self._set_depth("perspective", near, far)
        hw = math.tan(fov / 2.0)
        hh = hw / aspect
        self.window_tangents = (-hw, hw, -hh, hh)

    def _set_depth(self, name, near, far):
        if near <= 0.0:
            raise ScriptRuntimeError(f"{name}: the near distance must be positive, "
                                     f"not {near:g}")
        if far <= near:
            raise ScriptRuntimeError(f"{name}: the far distance must be greater than "
                                     f"the near distance ({far:g} <= {near:g})")
        self.near, self.far = near, far

    def window(self, left, right, bottom, top):
        """Explicit window on the near plane, in eye units (x right, y up).

        The window lies on the near plane (distance ``near`` in front of the eye) and
        replaces the centred window of ``perspective``; ``near`` and ``far`` stay. It
        is kept as the pyramid through it; a later ``perspective`` sets a centred
        window again.
        """
        l, r, b, t = (float(x) for x in _vec("window", left, right, bottom, top))
        if not (l < r and b < t):
            raise ScriptRuntimeError(
                "window: needs left < right and bottom < top")
        n = self.near
        self.window_tangents = (l / n, r / n, b / n, t / n)

    def set_viewport(self, left, right, bottom, top):
        """``viewport(l, r, b, t)`` in display coordinates; the window maps onto it."""
        l, r, b, t = (float(x) for x in _vec("viewport", left, right, bottom, top))
        if not (l < r and b < t):
            raise ScriptRuntimeError("viewport: needs left < right and bottom < top")
        self.viewport = (l, r, b, t)

    def set_backface(self, on):
        self.backface = bool(on)

    # ----------------------------------------------------------- derived

    @property
    def right(self):
        return np.cross(self.forward, self.up)

    @property
    def window_aspect(self) -> float:
        tl, tr, tb, tt = self.window_tangents
        return (tr - tl) / (tt - tb)

    @property
    def fov(self) -> float:
        """Full horizontal angle of a centred window of the current width."""
        tl, tr, _, _ = self.window_tangents
        return 2.0 * math.atan((tr - tl) / 2.0)

    def effective_viewport(self):
        """The viewport in use: the explicit one, or the default centred one."""
        if self.viewport is not None:
            return self.viewport
        a = self.window_aspect
        if a >= DISPLAY_WIDTH / DISPLAY_HEIGHT:
            w, h = DISPLAY_WIDTH, DISPLAY_WIDTH / a
        else:
            w, h = DISPLAY_HEIGHT * a, DISPLAY_HEIGHT
        x0 = (DISPLAY_WIDTH - w) / 2.0
        y0 = (DISPLAY_HEIGHT - h) / 2.0
        return (x0, x0 + w, y0, y0 + h)

    def view_matrix(self):
        """4x4 world -> eye (x right, y up, looking down -z)."""
        r, u, f = self.right, self.up, self.forward
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = r, u, -f
        m[:3, 3] = -m[:3, :3] @ self.eye
        return m

    def projection_matrix(self):
        """4x4 eye -> clip (an OpenGL frustum through the window tangents)."""
        tl, tr, tb, tt = self.window_tangents
        n, f = self.near, self.far
        m = np.zeros((4, 4))
        m[0, 0] = 2.0 / (tr - tl)
        m[0, 2] = (tr + tl) / (tr - tl)
        m[1, 1] = 2.0 / (tt - tb)
        m[1, 2] = (tt + tb) / (tt - tb)
        m[2, 2] = -(f + n) / (f - n)
        m[2, 3] = -2.0 * f * n / (f - n)
        m[3, 2] = -1.0
        return m

    def matrix(self):
        """4x4 world -> clip."""
        return self.projection_matrix() @ self.view_matrix()

    def to_clip(self, points):
        """(n,3) world points -> (n,4) homogeneous clip coordinates."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        m = self.matrix()
        return p @ m[:, :3].T + m[:, 3]

    def ndc_to_display(self, xy):
        """(n,2) normalised device x, y in [-1, 1] -> display coordinates."""
        l, r, b, t = self.effective_viewport()
        xy = np.asarray(xy, dtype=float)
        out = np.empty_like(xy)
        out[:, 0] = l + (xy[:, 0] + 1.0) * (0.5 * (r - l))
        out[:, 1] = b + (xy[:, 1] + 1.0) * (0.5 * (t - b))
        return out

    def project(self, points):
        """(n,3) world points -> (n,2) display coordinates (no clipping).

        Points on or behind the eye plane (w <= 0) come out as NaN.
        """
        c = self.to_clip(points)
        w = c[:, 3:4]
        with np.errstate(divide="ignore", invalid="ignore"):
            xy = np.where(w > 0.0, c[:, :2] / w, np.nan)
        return self.ndc_to_display(xy)

    # ------------------------------------------------------------ exports

    def camera_frame(self) -> dict:
        """The camera as plain numbers: eye, forward, up, right, fov, aspect, near,
        far, window tangents and the viewport in use."""
        tl, tr, tb, tt = self.window_tangents
        return {
            "eye": tuple(self.eye.tolist()),
            "forward": tuple(self.forward.tolist()),
            "up": tuple(self.up.tolist()),
            "right": tuple(self.right.tolist()),
            "fov": self.fov,
            "aspect": self.window_aspect,
            "near": self.near,
            "far": self.far,
            "window_tangents": (tl, tr, tb, tt),
            "viewport": self.effective_viewport(),
        }

    def display_tangents(self):
        """Tangent extents (left, right, bottom, top) seen by the whole 640x480
        display: the window -> viewport map extended to the display's borders."""
        tl, tr, tb, tt = self.window_tangents
        vl, vr, vb, vt = self.effective_viewport()
        sx = (tr - tl) / (vr - vl)
        sy = (tt - tb) / (vt - vb)
        return (tl + (0.0 - vl) * sx, tl + (DISPLAY_WIDTH - vl) * sx,
                tb + (0.0 - vb) * sy, tb + (DISPLAY_HEIGHT - vb) * sy)

    def blender_camera_params(self, resolution=(640, 480)) -> dict:
        """Settings for a Blender camera that sees exactly what the display shows.

        Apply them all: ``obj.matrix_world = matrix_world`` (or location and
        ``rotation_mode='QUATERNION'`` + ``rotation_quaternion``),
        ``cam.type='PERSP'``, ``cam.sensor_fit='HORIZONTAL'``, ``cam.angle`` (or
        ``lens`` with ``sensor_width``), ``shift_x``, ``shift_y``, ``clip_start``,
        ``clip_end``, and on the scene's render ``resolution_x``, ``resolution_y``,
        ``pixel_aspect_x``, ``pixel_aspect_y``. With them a world point that our
        pipeline puts at display (x, y) renders at pixel
        (x / 640 * resolution_x, y / 480 * resolution_y) from the image's bottom
        left corner. Blender's camera looks down its local -Z with +Y up, so the
        rotation's columns are (right, up, -forward). ``resolution`` is the render
        size to use; any size works if the pixel aspect returned is used with it.
        """
        rx, ry = int(resolution[0]), int(resolution[1])
        xl, xr, yb, yt = self.display_tangents()
        width = xr - xl
        height = yt - yb
        angle = 2.0 * math.atan(width / 2.0)
        # Blender: frame height = width * ycor * ry / rx with ycor = aspy / aspx.
        ycor = height / width * rx / ry
        if ycor >= 1.0:
            aspx, aspy = 1.0, ycor
        else:
            aspx, aspy = 1.0 / ycor, 1.0
        rot = np.column_stack([self.right, self.up, -self.forward])
        mw = np.eye(4)
        mw[:3, :3] = rot
        mw[:3, 3] = self.eye
        sensor_width = 36.0
        return {
            "location": tuple(self.eye.tolist()),
            "rotation_matrix": tuple(tuple(row) for row in rot.tolist()),
            "rotation_quaternion": _quaternion(rot),
            "matrix_world": tuple(tuple(row) for row in mw.tolist()),
            "type": "PERSP",
            "angle": angle,
            "sensor_fit": "HORIZONTAL",
            "sensor_width": sensor_width,
            "lens": sensor_width / 2.0 / math.tan(angle / 2.0),
            "shift_x": (xl + xr) / 2.0 / width,
            "shift_y": (yb + yt) / 2.0 / width,
            "clip_start": self.near,
            "clip_end": self.far,
            "resolution_x": rx,
            "resolution_y": ry,
            "pixel_aspect_x": aspx,
            "pixel_aspect_y": aspy,
        }


    @classmethod
    def from_camera_params(cls, params, backface=False) -> "Viewing":
        """The viewing state that draws what a Blender camera sees.

        The inverse of :meth:`blender_camera_params`, from plain numbers (no
        bpy): ``matrix_world`` (4x4, rows; or ``location`` + ``rotation_matrix``),
        ``type`` (only ``'PERSP'``), ``lens`` with ``sensor_width`` /
        ``sensor_height`` (or ``angle``, Blender's angle for the sensor fit),
        ``sensor_fit`` (``'AUTO'``, ``'HORIZONTAL'``, ``'VERTICAL'``),
        ``shift_x``, ``shift_y``, ``clip_start``, ``clip_end``,
        ``resolution_x``, ``resolution_y``, ``pixel_aspect_x``,
        ``pixel_aspect_y``. Missing keys take Blender's defaults.

        The camera's frame becomes the window (as tangent extents) and the
        image maps onto the display as a picture: the viewport is the largest
        rectangle of the image's shape (``resolution_x : resolution_y``)
        centred on the 640 x 480 display, the whole display for a 4:3 image.
        So a point Blender renders at ``(u, v)`` of the image (0..1 from the
        bottom left) is drawn at ``(vl + u (vr - vl), vb + v (vt - vb))``, and
        ``Viewing.from_camera_params(v.blender_camera_params())`` projects
        every point where ``v`` does. The camera's scale is ignored (its axes
        are made orthonormal, -Z first, then +Y).
        """
        p = dict(params)
        kind = str(p.get("type", "PERSP"))
        if kind != "PERSP":
            raise ScriptRuntimeError(
                f"only a perspective camera can be drawn through the Script "
                f"viewing pipeline (this camera is {kind})")
        if "matrix_world" in p:
            m = np.asarray(p["matrix_world"], dtype=float).reshape(4, 4)
            rot, eye = m[:3, :3], m[:3, 3]
        else:
            rot = np.asarray(p.get("rotation_matrix", np.eye(3)), dtype=float)
            eye = np.asarray(p.get("location", (0.0, 0.0, 0.0)), dtype=float)
        if not (np.all(np.isfinite(rot)) and np.all(np.isfinite(eye))):
            raise ScriptRuntimeError("camera: its transform is not finite")
        back, y = rot[:, 2], rot[:, 1]
        if np.linalg.norm(back) <= _EPS:
            raise ScriptRuntimeError("camera: its transform has zero scale")
        forward = -_unit(back)
        up = y - forward * np.dot(y, forward)
        if np.linalg.norm(up) <= 1e-9 * max(np.linalg.norm(y), _EPS):
            raise ScriptRuntimeError("camera: its transform has zero scale")

        fit = str(p.get("sensor_fit", "AUTO"))
        rx = float(p.get("resolution_x", 1920))
        ry = float(p.get("resolution_y", 1080))
        aspx = float(p.get("pixel_aspect_x", 1.0))
        aspy = float(p.get("pixel_aspect_y", 1.0))
        if min(rx, ry, aspx, aspy) <= 0.0:
            raise ScriptRuntimeError("camera: the render size must be positive")
        if "lens" in p:
            sensor = float(p.get("sensor_height", 24.0) if fit == "VERTICAL"
                           else p.get("sensor_width", 36.0))
            lens = float(p["lens"])
            k = sensor / lens if lens > 0.0 else math.nan   # 2 tan(angle / 2)
        else:
            angle = float(p["angle"])
            k = 2.0 * math.tan(angle / 2.0) if 0.0 < angle < math.pi else math.nan
        if not (math.isfinite(k) and k > 0.0):
            raise ScriptRuntimeError("camera: its field of view must be positive")
        horizontal = (fit == "HORIZONTAL"
                      or (fit == "AUTO" and aspx * rx >= aspy * ry))
        # Blender's view plane (BKE_camera_params_compute_viewplane), per unit
        # distance in front of the camera
        ycor = aspy / aspx
        viewfac = rx if horizontal else ycor * ry
        t = k / viewfac
        dx = float(p.get("shift_x", 0.0)) * viewfac
        dy = float(p.get("shift_y", 0.0)) * viewfac
        tangents = ((-0.5 * rx + dx) * t, (0.5 * rx + dx) * t,
                    (-0.5 * ycor * ry + dy) * t, (0.5 * ycor * ry + dy) * t)

        view = cls()
        view._set_depth("camera", float(p.get("clip_start", 0.1)),
                        float(p.get("clip_end", 1000.0)))
        view._set_frame(eye, forward, up)
        view.window_tangents = tuple(float(x) for x in tangents)
        a = rx / ry
        if a >= DISPLAY_WIDTH / DISPLAY_HEIGHT:
            w, h = DISPLAY_WIDTH, DISPLAY_WIDTH / a
        else:
            w, h = DISPLAY_HEIGHT * a, DISPLAY_HEIGHT
        x0, y0 = (DISPLAY_WIDTH - w) / 2.0, (DISPLAY_HEIGHT - h) / 2.0
        view.viewport = (x0, x0 + w, y0, y0 + h)
        view.backface = bool(backface)
        return view


def _quaternion(m):
    """(w, x, y, z) of a 3x3 rotation matrix (Shepperd's method)."""
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0.0:
        s = math.sqrt(tr + 1.0) * 2.0
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s,
             (m[1, 0] - m[0, 1]) / s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2.0
        q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s,
             (m[0, 2] + m[2, 0]) / s)
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2.0
        q = ((m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s,
             (m[1, 2] + m[2, 1]) / s)
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2.0
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s,
             (m[1, 2] + m[2, 1]) / s, 0.25 * s)
    q = np.array(q)
    q /= np.linalg.norm(q)
    if q[0] < 0:
        q = -q
    return tuple(float(x) for x in q)
