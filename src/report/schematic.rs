//! A drawn schematic of the drive train (inline SVG): inertias as discs in file order with their names and
//! polar inertias, elastic elements as springs between them with their kinds and stiffnesses, gears, ground
//! connections, the engine, the propeller and the excitations.

use crate::model::{ElementKind, End, Model};
use crate::report::num;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn stiffness_label(k: &ElementKind) -> String {
    match k {
        ElementKind::Shaft { stiffness, .. } | ElementKind::LinearCoupling { stiffness, .. } => {
            format!("{} MN·m/rad", num(stiffness / 1e6, 4))
        }
        ElementKind::DistributedShaft(s) => format!("{} MN·m/rad, distributed", num(s.static_stiffness() / 1e6, 4)),
        ElementKind::CatalogueCoupling(c) => format!("C_Tstat {} MN·m/rad", num(c.catalogue.static_stiffness / 1e6, 4)),
    }
}

/// SVG text of the schematic (width grows with the number of inertias).
pub fn schematic_svg(model: &Model) -> String {
    let n = model.nodes.len().max(1);
    let dx = 270.0;
    let width = 120.0 + dx * (n as f64 - 1.0) + 120.0;
    let (y0, height) = (130.0, 300.0);
    let x = |i: usize| 120.0 + dx * i as f64;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\" font-size=\"12\">\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>"
    );
    // elements: a zig-zag spring between the discs (arched when not neighbours), or down to ground
    for (k, e) in model.elements.iter().enumerate() {
        let colour = if matches!(e.kind, ElementKind::CatalogueCoupling(_) | ElementKind::LinearCoupling { .. }) {
            "#c0392b"
        } else {
            "#1f4e79"
        };
        let label = format!("{} ({})", esc(&e.name), e.kind.label());
        let value = esc(&stiffness_label(&e.kind));
        match (e.from, e.to) {
            (End::Node(a), End::Node(b)) => {
                let (xa, xb) = (x(a.min(b)), x(a.max(b)));
                let lift = if a.abs_diff(b) == 1 { 0.0 } else { 40.0 + 15.0 * k as f64 };
                let (ya, mid) = (y0 - lift, (xa + xb) / 2.0);
                let mut path =
                    format!("M{:.1},{y0:.1} L{:.1},{ya:.1} L{:.1},{ya:.1}", xa + 30.0, xa + 30.0, mid - 30.0);
                for z in 0..6 {
                    let yy = if z % 2 == 0 { ya - 8.0 } else { ya + 8.0 };
                    path += &format!(" L{:.1},{yy:.1}", mid - 25.0 + 10.0 * z as f64);
                }
                path += &format!(" L{:.1},{ya:.1} L{:.1},{ya:.1} L{:.1},{y0:.1}", mid + 30.0, xb - 30.0, xb - 30.0);
                s += &format!("<path d=\"{path}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"/>");
                let ty = ya - 30.0;
                s += &format!(
                    "<text x=\"{mid:.1}\" y=\"{ty:.1}\" text-anchor=\"middle\" fill=\"{colour}\">{label}</text>\
                     <text x=\"{mid:.1}\" y=\"{:.1}\" text-anchor=\"middle\" fill=\"{colour}\">{value}</text>",
                    ty + 14.0
                );
            }
            (End::Node(a), End::Ground) | (End::Ground, End::Node(a)) => {
                let xa = x(a);
                s += &format!(
                    "<line x1=\"{xa:.1}\" y1=\"{:.1}\" x2=\"{xa:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-width=\"2\"/>\
                     <line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"black\" stroke-width=\"3\"/>\
                     <text x=\"{:.1}\" y=\"{:.1}\" fill=\"{colour}\">{label} to ground: {value}</text>",
                    y0 - 45.0,
                    y0 - 95.0,
                    xa - 20.0,
                    y0 - 95.0,
                    xa + 20.0,
                    y0 - 95.0,
                    xa + 8.0,
                    y0 - 80.0
                );
            }
            (End::Ground, End::Ground) => {}
        }
    }
    for g in &model.gears {
        let (xa, xb) = (x(g.from.min(g.to)), x(g.from.max(g.to)));
        s += &format!(
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#555\" stroke-width=\"3\" \
             stroke-dasharray=\"6,4\"/><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{} (gear, ratio {})</text>",
            xa + 30.0,
            y0 + 30.0,
            xb - 30.0,
            y0 + 30.0,
            (xa + xb) / 2.0,
            y0 + 48.0,
            esc(&g.name),
            num(g.ratio, 5)
        );
    }
    // discs, names, inertias and roles
    let engine = model.engine.as_ref().map(|e| e.node);
    let propeller = model.propeller.as_ref().map(|p| p.node);
    for (i, node) in model.nodes.iter().enumerate() {
        let xi = x(i);
        let fill = if Some(i) == engine {
            "#f5cba7"
        } else if Some(i) == propeller {
            "#aed6f1"
        } else {
            "#d5d8dc"
        };
        s += &format!(
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"60\" height=\"90\" rx=\"6\" fill=\"{fill}\" stroke=\"black\"/>\
             <text x=\"{xi:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-weight=\"bold\">{}</text>\
             <text x=\"{xi:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{} kg·m²</text>",
            xi - 30.0,
            y0 - 45.0,
            y0 + 65.0,
            esc(&node.name),
            y0 + 81.0,
            num(node.inertia, 5)
        );
        let mut role = Vec::new();
        if Some(i) == engine {
            role.push("engine (governor)".to_string());
        }
        if Some(i) == propeller {
            role.push("propeller".to_string());
        }
        if node.damping > 0.0 {
            role.push(format!("loss {} N·m·s/rad", num(node.damping, 4)));
        }
        for ex in model.excitations.iter().filter(|x| x.node == i) {
            role.push(format!("order {} excitation {} kN·m", num(ex.order, 3), num(ex.amplitude / 1e3, 4)));
        }
        for (r, text) in role.iter().enumerate() {
            s += &format!(
                "<text x=\"{xi:.1}\" y=\"{:.1}\" text-anchor=\"middle\" fill=\"#444\">{}</text>",
                y0 + 97.0 + 15.0 * r as f64,
                esc(text)
            );
        }
    }
    s += "</svg>";
    s
}
