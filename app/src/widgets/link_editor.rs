//! The editor's links between chambers: per link its name, the two chambers it joins (a bag's
//! main chamber or its inner bag), its area, discharge model and optional burst pressure
//! difference, with its validation messages in place.

use crate::widgets::discharge_row::discharge_row;
use crate::widgets::param::{ERROR_COLOR, entry_row, message_row};
use airbag_core::document::catalog::{self, Scope};
use airbag_core::physics::chamber::{ChamberRef, Link};
use airbag_core::{Design, Problems};
use egui::{Grid, RichText, Ui};

/// A change to the design's links, applied after the editor has drawn its rows.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum LinkEdit {
    /// Add a link between two different chambers ([`new_link`]).
    Add,
    /// Remove the link at this index.
    Remove(usize),
}

/// What a link does, on the section and its "add" button.
const TIP: &str = "An orifice between two chambers (two bags, or a bag and its inner bag): gas flows either way by the vents' compressible orifice law, from the higher pressure, optionally held shut by a diaphragm until the pressure difference reaches its burst value (docs/model.md, 'Chambers and links'). Linked chambers must hold the same gas and be inextensible.";

/// Every chamber of `design` a link can join: each bag's main chamber, then its inner bag.
pub fn chambers(design: &Design) -> Vec<ChamberRef> {
    design
        .bags
        .iter()
        .flat_map(|b| {
            std::iter::once(ChamberRef::main(&b.name))
                .chain(b.inner.as_ref().map(|_| ChamberRef::inner(&b.name)))
        })
        .collect()
}

/// How a chamber is named for people: the bag's name, or its inner bag's name and the bag.
pub fn chamber_label(design: &Design, r: &ChamberRef) -> String {
    match design.bags.iter().find(|b| b.name == r.bag) {
        Some(b) if r.inner => match &b.inner {
            Some(n) => format!("{} (inner bag of {})", n.name, b.name),
            None => r.to_string(),
        },
        _ => r.to_string(),
    }
}

/// The link the "➕ Link" button adds: the first pair of chambers not linked yet, preferring a
/// bag and its own inner bag, then two bags (the first pair again, a second orifice in
/// parallel, when every pair is linked; the first chamber to itself, a validation problem,
/// when the design has only one). Thin-plate discharge, 0.01 m², no diaphragm.
pub fn new_link(design: &Design) -> Link {
    let all = chambers(design);
    let linked = |a: &ChamberRef, b: &ChamberRef| {
        design
            .links
            .iter()
            .any(|l| (&l.a == a && &l.b == b) || (&l.a == b && &l.b == a))
    };
    let mut pairs: Vec<(ChamberRef, ChamberRef)> = design
        .bags
        .iter()
        .filter(|b| b.inner.is_some())
        .map(|b| (ChamberRef::main(&b.name), ChamberRef::inner(&b.name)))
        .collect();
    for (k, a) in all.iter().enumerate() {
        for b in &all[k + 1..] {
            pairs.push((a.clone(), b.clone()));
        }
    }
    let first = all.first().cloned().unwrap_or_default();
    let (a, b) = pairs
        .iter()
        .find(|(a, b)| !linked(a, b))
        .or(pairs.first())
        .cloned()
        .unwrap_or_else(|| (first.clone(), first));
    let taken: Vec<&str> = design.links.iter().map(|l| l.name.as_str()).collect();
    let name = (1..)
        .map(|k| {
            if k == 1 {
                "link".to_owned()
            } else {
                format!("link {k}")
            }
        })
        .find(|n| !taken.contains(&n.as_str()))
        .unwrap_or_else(|| "link".to_owned());
    Link {
        name,
        a,
        b,
        ..Link::default()
    }
}

/// Points the links' sides that name bag `old` at `new` (the bag was renamed).
pub fn rename_bag(links: &mut [Link], old: &str, new: &str) {
    for side in links.iter_mut().flat_map(|l| [&mut l.a, &mut l.b]) {
        if side.bag == old {
            side.bag = new.to_owned();
        }
    }
}

/// Carries out `edit` on `design`.
pub fn apply(design: &mut Design, edit: LinkEdit) {
    match edit {
        LinkEdit::Add => {
            let link = new_link(design);
            design.links.push(link);
        }
        LinkEdit::Remove(k) if k < design.links.len() => {
            design.links.remove(k);
        }
        LinkEdit::Remove(_) => {}
    }
}

/// The links section: one group per link and the "➕ Link" button.
pub fn ui(ui: &mut Ui, design: &mut Design, problems: Option<&Problems>) -> Option<LinkEdit> {
    let mut edit = None;
    let all = chambers(design);
    let labels: Vec<String> = all.iter().map(|r| chamber_label(design, r)).collect();
    ui.label(RichText::new(TIP).small().weak());
    for (k, link) in design.links.iter_mut().enumerate() {
        ui.push_id(("link", k), |ui| {
            if link_ui(ui, k, link, &all, &labels, problems) {
                edit = Some(LinkEdit::Remove(k));
            }
        });
    }
    if ui
        .add_enabled(all.len() >= 2, egui::Button::new("➕ Link"))
        .on_hover_text(TIP)
        .on_disabled_hover_text("A link joins two chambers: add a bag or an inner bag first.")
        .clicked()
    {
        edit = Some(LinkEdit::Add);
    }
    if let Some(p) = problems.and_then(|p| p.at("links")) {
        ui.colored_label(ERROR_COLOR, format!("⚠ {}", p.message));
    }
    edit
}

/// One link's group; true when its remove button was clicked.
fn link_ui(
    ui: &mut Ui,
    k: usize,
    link: &mut Link,
    all: &[ChamberRef],
    labels: &[String],
    problems: Option<&Problems>,
) -> bool {
    let lp = format!("links[{k}]");
    let mut remove = false;
    let message = |ui: &mut Ui, path: &str| {
        if let Some(p) = problems.and_then(|p| p.at(path)) {
            message_row(ui, &p.message);
        }
    };
    egui::Frame::group(ui.style()).show(ui, |ui| {
        ui.horizontal(|ui| {
            ui.label(RichText::new("Link").strong());
            ui.add(egui::TextEdit::singleline(&mut link.name).desired_width(90.0))
                .accessible_name(format!("Link {} name", k + 1))
                .on_hover_text("The link's name, unique among the links (used in the results).");
            if ui
                .small_button("🗑")
                .accessible_name(format!("Remove link {}", link.name))
                .on_hover_text("Remove this link")
                .clicked()
            {
                remove = true;
            }
        });
        let name = link.name.clone();
        Grid::new("link_grid")
            .num_columns(3)
            .spacing([8.0, 4.0])
            .show(ui, |ui| {
                message(ui, &format!("{lp}.name"));
                for (side, r) in [("a", &mut link.a), ("b", &mut link.b)] {
                    ui.label(format!("Side {}", side.to_uppercase()))
                        .on_hover_text(
                            "A chamber the link joins: a bag's main chamber or its inner bag.",
                        );
                    let current = all
                        .iter()
                        .position(|c| c == r)
                        .map_or_else(|| format!("{r} (missing)"), |i| labels[i].clone());
                    egui::ComboBox::from_id_salt(("side", side))
                        .selected_text(current)
                        .width(180.0)
                        .show_ui(ui, |ui| {
                            for (c, label) in all.iter().zip(labels) {
                                if ui.selectable_label(c == r, label).clicked() {
                                    *r = c.clone();
                                }
                            }
                        })
                        .response
                        .accessible_name(format!("{name}: side {side}"));
                    ui.label("");
                    ui.end_row();
                    for f in ["", ".bag", ".inner"] {
                        message(ui, &format!("{lp}.{side}{f}"));
                    }
                }
                for e in catalog::of_scope(Scope::Link, "") {
                    if e.field == catalog::LINK_DISCHARGE.field {
                        continue;
                    }
                    if let Some(slot) = e.link_slot(link) {
                        entry_row(
                            ui,
                            e,
                            e.path_in(&lp),
                            format!("{name}: {}", e.info().name),
                            slot,
                            problems,
                        );
                    }
                }
                discharge_row(
                    ui,
                    &format!("{name}: c_D"),
                    &format!("{lp}.discharge"),
                    &mut link.discharge,
                    problems,
                );
            });
    });
    remove
}

#[cfg(test)]
mod tests {
    use super::*;
    use airbag_core::physics::chamber::InnerBag;

    #[test]
    fn a_new_link_joins_a_bag_and_its_inner_bag_then_two_unlinked_chambers() {
        let mut d = Design::default();
        d.bags[0].inner = Some(InnerBag::default());
        let name = d.bags[0].name.clone();
        let l = new_link(&d);
        assert_eq!(
            (l.a.clone(), l.b.clone()),
            (ChamberRef::main(&name), ChamberRef::inner(&name))
        );
        apply(&mut d, LinkEdit::Add);
        apply(&mut d, LinkEdit::Add);
        assert_eq!(d.links.len(), 2);
        assert_eq!(d.links[1].name, "link 2");
        // Only two chambers, their pair taken: the second is that pair again, in parallel.
        assert_eq!(
            (&d.links[1].a, &d.links[1].b),
            (&d.links[0].a, &d.links[0].b)
        );
        apply(&mut d, LinkEdit::Remove(0));
        apply(&mut d, LinkEdit::Remove(7));
        assert_eq!(d.links.len(), 1);
        assert_eq!(d.links[0].name, "link 2");
    }

    #[test]
    fn renaming_a_bag_keeps_its_links() {
        let mut links = vec![Link {
            a: ChamberRef::main("left"),
            b: ChamberRef::inner("left"),
            ..Link::default()
        }];
        rename_bag(&mut links, "left", "port");
        assert_eq!(links[0].a, ChamberRef::main("port"));
        assert_eq!(links[0].b, ChamberRef::inner("port"));
    }
}
