//! SI definitions of the units the models use, so UnitDefinitions is derived from the variables
//! instead of being written by hand.

/// A unit as `<Unit name><BaseUnit .../></Unit>`: exponents of the SI base units and a factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub factor: f64,
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32, factor: f64) -> UnitDef {
    UnitDef {
        name,
        kg,
        m,
        s,
        rad,
        factor,
    }
}

const UNITS: &[UnitDef] = &[
    unit("m", 0, 1, 0, 0, 1.0),
    unit("m/s", 0, 1, -1, 0, 1.0),
    unit("m/s2", 0, 1, -2, 0, 1.0),
    unit("s", 0, 0, 1, 0, 1.0),
    unit("1/s", 0, 0, -1, 0, 1.0),
    unit("1/s2", 0, 0, -2, 0, 1.0),
    unit("1/s3", 0, 0, -3, 0, 1.0),
    unit("1/m", 0, -1, 0, 0, 1.0),
    unit("s/m", 0, -1, 1, 0, 1.0),
    unit("Hz", 0, 0, -1, 0, 1.0),
    unit("rad", 0, 0, 0, 1, 1.0),
    unit("rad/s", 0, 0, -1, 1, 1.0),
    unit("deg", 0, 0, 0, 1, std::f64::consts::PI / 180.0),
    unit("deg/s", 0, 0, -1, 1, std::f64::consts::PI / 180.0),
    unit("kg", 1, 0, 0, 0, 1.0),
    unit("kg.m2", 1, 2, 0, 0, 1.0),
    unit("kg/m3", 1, -3, 0, 0, 1.0),
    unit("N", 1, 1, -2, 0, 1.0),
    unit("N.m", 1, 2, -2, 0, 1.0),
    unit("N.s/m", 1, 0, -1, 0, 1.0),
    unit("N.m.s/rad", 1, 2, -1, -1, 1.0),
    unit("N/m", 1, 0, -2, 0, 1.0),
    unit("m2", 0, 2, 0, 0, 1.0),
];

/// The definition of a unit by its name, if the layer knows it.
pub fn lookup(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}

#[cfg(test)]
mod tests {
    #[test]
    fn names_are_unique() {
        for (i, a) in super::UNITS.iter().enumerate() {
            assert!(
                super::UNITS[i + 1..].iter().all(|b| b.name != a.name),
                "{}",
                a.name
            );
        }
    }
}
