//! Where things are: the scene geometry of a VirtualHome graph and the top-down projection of
//! the floor plan.
//!
//! Every WAH node carries a `bounding_box` (centre and size of a box aligned with the world
//! axes, in metres: Unity's renderer bounds, so an object's rotation is already in its extent)
//! and an `obj_transform` (position, rotation as a quaternion `[x, y, z, w]`, scale). VirtualHome
//! is Unity: `y` is up and the axes are left-handed, so seen from above `x` runs to the right and
//! `z` away from the viewer, i.e. up the page. [`PlanProjection`] is that orthographic view,
//! scaled and shifted onto a picture: a 2×3 projection matrix followed by an affine map.

use nalgebra::{Matrix2x3, Point2, Point3, Quaternion, UnitQuaternion, Vector2, Vector3};

/// A box aligned with the world axes (a node's `bounding_box`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneBox {
    /// Centre, in metres.
    pub center: Point3<f64>,
    /// Full extent along x, y and z, in metres.
    pub size: Vector3<f64>,
}

impl SceneBox {
    /// A box from the file's `center` and `size` triples.
    pub fn new(center: [f64; 3], size: [f64; 3]) -> SceneBox {
        SceneBox { center: Point3::from(center), size: Vector3::from(size) }
    }

    /// Its eight corners.
    pub fn corners(&self) -> [Point3<f64>; 8] {
        let h = self.size / 2.0;
        std::array::from_fn(|i| {
            let sign = |bit: usize| if i & (1 << bit) == 0 { -1.0 } else { 1.0 };
            self.center + Vector3::new(sign(0) * h.x, sign(1) * h.y, sign(2) * h.z)
        })
    }

    /// Whether every size is finite and none is negative.
    pub fn is_valid(&self) -> bool {
        self.center.iter().all(|c| c.is_finite()) && self.size.iter().all(|s| s.is_finite() && *s >= 0.0)
    }
}

/// A node's `obj_transform`: where its pivot is and how it is turned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Pivot position, in metres.
    pub position: Point3<f64>,
    /// Rotation (normalised from the file's `[x, y, z, w]`).
    pub rotation: UnitQuaternion<f64>,
}

impl Transform {
    /// A transform from the file's position and `[x, y, z, w]` rotation; `None` when the
    /// quaternion is zero or not finite.
    pub fn new(position: [f64; 3], rotation: [f64; 4]) -> Option<Transform> {
        let [x, y, z, w] = rotation;
        let q = Quaternion::new(w, x, y, z);
        let ok = q.coords.iter().all(|c| c.is_finite()) && q.norm() > 1e-9;
        ok.then(|| Transform { position: Point3::from(position), rotation: UnitQuaternion::from_quaternion(q) })
    }

    /// The direction the node's local `+z` (Unity's forward) points to, in the world.
    pub fn forward(&self) -> Vector3<f64> {
        self.rotation * Vector3::z()
    }
}

/// A node's place in the scene: its box and, when the file gives one, its transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The world-aligned bounds.
    pub bounds: SceneBox,
    /// The pivot and rotation.
    pub transform: Option<Transform>,
}

/// A rectangle on the plan (or on a picture), `min` the top-left corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Top-left corner.
    pub min: Point2<f64>,
    /// Bottom-right corner.
    pub max: Point2<f64>,
}

impl Rect {
    /// The smallest rectangle holding `points` (`None` when there are none).
    pub fn around(points: impl IntoIterator<Item = Point2<f64>>) -> Option<Rect> {
        points.into_iter().fold(None, |acc: Option<Rect>, p| {
            Some(match acc {
                None => Rect { min: p, max: p },
                Some(r) => Rect { min: r.min.inf(&p), max: r.max.sup(&p) },
            })
        })
    }

    /// Width and height.
    pub fn size(&self) -> Vector2<f64> {
        self.max - self.min
    }

    /// The centre.
    pub fn center(&self) -> Point2<f64> {
        nalgebra::center(&self.min, &self.max)
    }

    /// Area (0 for a degenerate rectangle).
    pub fn area(&self) -> f64 {
        let s = self.size();
        s.x.max(0.0) * s.y.max(0.0)
    }
}

/// The top-down orthographic view of the scene, fitted onto a picture: world point → picture
/// point (x right, y down).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanProjection {
    /// World to plan metres: keeps `x`, drops `y` (up), and turns `z` (away from the viewer,
    /// up the page) into picture `y` (down the page).
    onto_plan: Matrix2x3<f64>,
    /// Picture units per metre.
    scale: f64,
    /// Where plan metres `(0, 0)` land on the picture.
    offset: Vector2<f64>,
}

impl PlanProjection {
    /// The projection that fits `extent` (plan metres, from [`PlanProjection::plan_rect`] of the
    /// scene's boxes) into a `width` × `height` picture with `margin` units on every side, the
    /// same scale both ways and centred.
    pub fn fit(extent: &Rect, width: f64, height: f64, margin: f64) -> PlanProjection {
        let onto_plan = Self::onto_plan();
        let size = extent.size();
        let room = Vector2::new((width - 2.0 * margin).max(1.0), (height - 2.0 * margin).max(1.0));
        let scale = (room.x / size.x.max(1e-6)).min(room.y / size.y.max(1e-6));
        let used = size * scale;
        let corner = Vector2::new(margin, margin) + (room - used) / 2.0;
        PlanProjection { onto_plan, scale, offset: corner - extent.min.coords * scale }
    }

    fn onto_plan() -> Matrix2x3<f64> {
        Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0)
    }

    /// A world point in plan metres (before fitting).
    pub fn plan_point(p: &Point3<f64>) -> Point2<f64> {
        Point2::from(Self::onto_plan() * p.coords)
    }

    /// A box's footprint in plan metres: the rectangle around its projected corners.
    pub fn plan_rect(b: &SceneBox) -> Rect {
        Rect::around(b.corners().iter().map(Self::plan_point)).expect("a box has corners")
    }

    /// Picture units per metre.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// A world point on the picture.
    pub fn point(&self, p: &Point3<f64>) -> Point2<f64> {
        Point2::from(self.onto_plan * p.coords * self.scale + self.offset)
    }

    /// A plan point (metres) on the picture.
    pub fn plan_to_picture(&self, p: &Point2<f64>) -> Point2<f64> {
        Point2::from(p.coords * self.scale + self.offset)
    }

    /// A box's footprint on the picture.
    pub fn rect(&self, b: &SceneBox) -> Rect {
        let r = Self::plan_rect(b);
        Rect { min: self.plan_to_picture(&r.min), max: self.plan_to_picture(&r.max) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_projects_onto_its_footprint_with_z_up_the_page() {
        let b = SceneBox::new([2.0, 1.0, 3.0], [4.0, 2.0, 2.0]);
        let r = PlanProjection::plan_rect(&b);
        assert_eq!((r.min.x, r.max.x), (0.0, 4.0));
        // z from 2 to 4 becomes picture y from -4 to -2: larger z is higher on the page.
        assert_eq!((r.min.y, r.max.y), (-4.0, -2.0));
    }

    #[test]
    fn fitting_keeps_the_aspect_and_the_margins() {
        let extent = Rect { min: Point2::new(0.0, 0.0), max: Point2::new(10.0, 5.0) };
        let p = PlanProjection::fit(&extent, 220.0, 220.0, 10.0);
        assert!((p.scale() - 20.0).abs() < 1e-12);
        let tl = p.plan_to_picture(&extent.min);
        let br = p.plan_to_picture(&extent.max);
        assert!((tl.x - 10.0).abs() < 1e-9 && (br.x - 210.0).abs() < 1e-9);
        // 100 units tall, centred in 200.
        assert!((tl.y - 60.0).abs() < 1e-9 && (br.y - 160.0).abs() < 1e-9);
    }

    #[test]
    fn a_transform_turns_forward() {
        // A quarter turn about y: Unity forward (+z) becomes +x.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let t = Transform::new([0.0; 3], [0.0, s, 0.0, s]).unwrap();
        let f = t.forward();
        assert!((f.x - 1.0).abs() < 1e-9 && f.z.abs() < 1e-9);
        assert!(Transform::new([0.0; 3], [0.0; 4]).is_none());
    }
}
