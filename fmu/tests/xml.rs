//! The XML the builder writes, parsed by a real XML parser: `modelDescription.xml` (the
//! licence attributes, unique names and value references) and the OSP model descriptions
//! against the OSP-IS 1.0 schema's structure (root element, namespace and version; the groups
//! in the order of the schema's `VariableGroups` sequence; 1 to 3 variables in a typed group;
//! every `ref` a variable of the FMU, with its unit; one causality per group, as the OSP-IS
//! validator requires).

use std::collections::HashSet;

use ttas_fmu::model_variables;
use ttas_fmu::vars::{model_description, osp_model_description, Causality, Model, OSP_GROUP_ORDER};

const OSP_NS: &str = "https://open-simulation-platform.com/OspModelDescription/1.0.0";

#[test]
fn model_descriptions_parse_and_carry_the_licence() {
    for model in Model::ALL {
        let vars = model_variables(model);
        let xml = model_description(model, &vars, "0.1.0");
        let doc = roxmltree::Document::parse(&xml).expect("well-formed modelDescription.xml");
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "fmiModelDescription");
        assert_eq!(root.attribute("license"), Some("MIT OR Apache-2.0"));
        assert!(root
            .attribute("copyright")
            .is_some_and(|c| c.contains("the ttas developers")));
        assert_eq!(root.attribute("guid"), Some(model.guid()));
        let scalars: Vec<_> = root
            .descendants()
            .filter(|n| n.has_tag_name("ScalarVariable"))
            .collect();
        assert_eq!(scalars.len(), vars.len());
        let names: HashSet<_> = scalars.iter().map(|n| n.attribute("name")).collect();
        assert_eq!(names.len(), vars.len(), "{model:?}: names are unique");
        let refs: HashSet<_> = scalars
            .iter()
            .map(|n| {
                let ty = n.first_element_child().unwrap().tag_name().name();
                (ty == "Integer", n.attribute("valueReference"))
            })
            .collect();
        assert_eq!(
            refs.len(),
            vars.len(),
            "{model:?}: value references are unique"
        );
    }
}

#[test]
fn osp_model_descriptions_follow_the_osp_is_schema() {
    for model in Model::ALL {
        let vars = model_variables(model);
        let xml = osp_model_description(model, &vars);
        let doc = roxmltree::Document::parse(&xml).expect("well-formed OSP model description");
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "OspModelDescription");
        assert_eq!(root.tag_name().namespace(), Some(OSP_NS));
        assert_eq!(root.attribute("version"), Some("1.0"));
        let groups_el: Vec<_> = root.children().filter(|n| n.is_element()).collect();
        assert_eq!(groups_el.len(), 1);
        assert_eq!(groups_el[0].tag_name().name(), "VariableGroups");
        let mut last = 0;
        let mut names = HashSet::new();
        let mut count = 0;
        for g in groups_el[0].children().filter(|n| n.is_element()) {
            count += 1;
            let kind = g.tag_name().name();
            assert_eq!(g.tag_name().namespace(), Some(OSP_NS));
            let pos = OSP_GROUP_ORDER
                .iter()
                .position(|k| *k == kind)
                .unwrap_or_else(|| panic!("{kind} is not a group element this crate uses"));
            assert!(pos >= last, "{kind} after {}", OSP_GROUP_ORDER[last]);
            last = pos;
            let name = g.attribute("name").expect("a group has a name");
            assert!(names.insert(name.to_owned()), "group {name} is repeated");
            let members: Vec<_> = g.children().filter(|n| n.is_element()).collect();
            assert!(!members.is_empty(), "{name} is empty");
            if kind != "Generic" {
                assert!(
                    members.len() <= 3,
                    "{name}: a {kind} holds 1 to 3 variables"
                );
            }
            let mut causalities = HashSet::new();
            for m in members {
                assert_eq!(m.tag_name().name(), "Variable");
                let r = m.attribute("ref").expect("a Variable has a ref");
                let v = vars
                    .iter()
                    .find(|v| v.name == r)
                    .unwrap_or_else(|| panic!("{name}: {r} is not a variable of {model:?}"));
                assert_eq!(m.attribute("unit"), v.unit, "{r}");
                assert!(v.causality != Causality::Parameter, "{r}");
                causalities.insert(v.causality as u8);
            }
            assert_eq!(causalities.len(), 1, "{name}: one causality per group");
        }
        assert!(count >= 2);
        // The groups the pair is connected by exist on both sides with the same sizes.
        assert!(names.contains("measurement") && names.contains("tagline_command"));
    }
}
