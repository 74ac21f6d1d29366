#!/usr/bin/env python3
"""Writes the cases of tests/test_null_args.c from the public headers.

For every public function and every pointer parameter (the error excepted)
one case calls the function with NULL there and a valid value everywhere
else (the fixture `world` of test_null_args.c). A new function is covered
the day it is declared; a parameter type the script cannot fill stops the
build, naming the function, so nothing is skipped silently.

    null_args.py OUTPUT HEADER...
"""
import re
import sys

# Parameters that may be NULL, as the headers document them ("or NULL",
# "may be NULL", "NULL when capacity is 0": the fixture's counts are 0): the
# call may then succeed. Keyed by function name; "*" applies to every one.
OPTIONAL = {
    "*": {"def", "opts", "report", "allocator"},
    "scm_graphic_render": {"order"},
    "scm_graphic_tug_point_position": {"jac"},
    "scm_graphic_add_group": {"group", "item"},
    "scm_instance_tug_points": {"row_weights"},
    "scm_instance_tug": {"row_weights"},
    "scm_tugger_tug_params": {"row_weights"},
    "scm_model_jacobian": {"params"},
    "scm_instance_jacobian": {"params"},
    "scm_model_data_zones": {"zones"},
    "scm_file_write": {"closure"},
    "scm_cairo_write": {"closure"},
    "scm_file_load_buffer": {"name"},
    "scm_scene_get_factor": {"simplex", "weights"},
    "scm_scene_get_spec": {"buf", "length"},
    "scm_scene_model_parent": {"parent"},
    "scm_scene_set_draw_order": {"models"},
    "scm_scene_tug": {"extra_locked"},
    "scm_clip_get_key": {"time", "simplex", "weights"},
    "scm_scene_add_oscillator": {"behavior"},
    "scm_scene_add_mass_spring": {"behavior"},
    "scm_scene_add_squash_stretch": {"behavior"},
    "scm_scene_get_mass": {"position", "velocity"},
}

# Value expressions for the parameters that are not varied, by type.
VALUES = {
    "size_t": "0",
    "double": "0.0",
    "int": "0",
    "size_t *": "w->sizes",
    "const size_t *": "w->sizes",
    "double *": "w->doubles",
    "const double *": "w->doubles",
    "double[]": "w->doubles",
    "const double[]": "w->doubles",
    "int *": "w->ints",
    "int32_t *": "w->int32s",
    "const int32_t *": "w->int32s",
    "const char *": '""',
    "char *": "w->chars",
    "const char *const *": "w->names",
    "const char *const *const *": "w->name_lists",
    "scm_complex *const *": "w->complexes",
    "unsigned char *": "w->bytes",
    "void *": "w->bytes",
    "scm_write_fn": "sink",
    "cairo_t *": "w->cr",
    "const scm_allocator *": "NULL",
    "const scm_binding *": "w->bindings",
    "scm_binding": "w->bindings[0]",
    "scm_mesh_report *": "&w->mesh_report",
    "scm_polyline *": "&w->polyline",
}
# Queries whose answer for a NULL object is not 0 but the documented "none".
NONE_ON_NULL = {"scm_state_factor_simplex": "(size_t)-1", "scm_state_zone": "(size_t)-1"}
ENUMS = {"scm_status", "scm_image_format", "scm_transform_kind", "scm_param_mode"}
# Objects of the fixture, by type name.
OBJECTS = {"scm_complex", "scm_space", "scm_model", "scm_state", "scm_instance",
           "scm_graphic", "scm_display_list", "scm_tugger", "scm_scene", "scm_clip",
           "scm_file", "scm_mesh"}


def prototypes(headers):
    for path in headers:
        text = re.sub(r"/\*.*?\*/", "", open(path, encoding="utf-8").read(), flags=re.S)
        for ret, name, args in re.findall(
                r"SCM_API\s+([^;(]+?)\s*\b(scm_\w+)\s*\(([^)]*)\)\s*;", text, flags=re.S):
            params = []
            for p in args.split(","):
                p = " ".join(p.split())
                if p == "void":
                    continue
                m = re.match(r"(.*?)\s*\b(\w+)\s*(\[\w*\])?$", p)
                ptype, pname = m.group(1).replace(" *", " *").strip(), m.group(2)
                if m.group(3):
                    ptype += "[]"
                params.append((ptype, pname))
            yield " ".join(ret.split()), name, params, path.endswith("scm_cairo.h")


def is_pointer(ptype):
    return ptype.endswith("*") or ptype.endswith("[]") or ptype == "scm_write_fn"


def value(fn, ptype, index, inits, defaults):
    """The expression for a parameter that is not NULL in this case."""
    if ptype == "scm_error *":
        return "err"
    if ptype in VALUES:
        return VALUES[ptype]
    if ptype in ENUMS:
        return "(%s)0" % ptype
    base = ptype.replace("const ", "").rstrip(" *").strip()
    stars = ptype.count("*")
    if stars == 1 and base in OBJECTS:
        return "w->" + base[4:]
    if stars == 2 and base in OBJECTS:
        inits.append("%s *out%d = NULL;" % (base, index))
        inits.append("#define CLEANUP%d if (out%d != NULL) %s_destroy(out%d);" %
                     (index, index, base, index))
        return "&out%d" % index
    if stars == 1 and base in defaults:
        inits.append("%s local%d = %s();" % (base, index, defaults[base]))
        return "&local%d" % index
    sys.exit("null_args.py: %s: no value for a parameter of type '%s'; "
             "teach VALUES or the fixture about it" % (fn, ptype))


def case(ret, fn, params, vary, defaults):
    inits, args = [], []
    for i, (ptype, pname) in enumerate(params):
        args.append("NULL" if i == vary else value(fn, ptype, i, inits, defaults))
    call = "%s(%s)" % (fn, ", ".join(args))
    body = [x for x in inits if not x.startswith("#define")]
    cleanups = [re.sub(r"#define CLEANUP\d+ ", "", x) for x in inits if x.startswith("#define")]
    if ret == "scm_status":
        body.append("r->status = %s;" % call)
    elif ret == "void":
        body.append("%s;" % call)
    elif ret in ENUMS or ret == "int":
        body.append("r->zero = (int)%s == 0;" % call)
    else:
        body.append("r->zero = %s == %s;" % (call, NONE_ON_NULL.get(fn, "0")))
    body += cleanups
    return body


def main():
    out, headers = sys.argv[1], sys.argv[2:]
    protos = list(prototypes(headers))
    # Initialisers: functions of no arguments returning a struct.
    defaults = {ret: name for ret, name, params, _ in protos
                if not params and ret.startswith("scm_") and ret not in ENUMS}
    lines = ["/* Generated by tests/null_args.py from the public headers: do not edit. */", ""]
    table = []
    for ret, fn, params, cairo in protos:
        optional = OPTIONAL["*"] | OPTIONAL.get(fn, set())
        for i, (ptype, pname) in enumerate(params):
            if not is_pointer(ptype) or ptype in ("scm_error *", "const scm_allocator *"):
                continue
            n = len(table)
            if cairo:
                lines.append("#if SCM_HAS_CAIRO")
            lines.append("static void case_%d(world *w, scm_error *err, case_result *r)" % n)
            lines.append("{")
            lines.append("    (void)w; (void)err; (void)r;")
            lines += ["    " + x for x in case(ret, fn, params, i, defaults)]
            lines.append("}")
            if cairo:
                lines.append("#endif")
            kind = ("RET_STATUS" if ret == "scm_status" else "RET_VOID" if ret == "void"
                    else "RET_VALUE")
            table.append((cairo, '{"%s", "%s", %d, %d, %s, case_%d}' %
                          (fn, pname, i, int(pname in optional), kind, n)))
    lines.append("")
    lines.append("static const null_case null_cases[] = {")
    for cairo, row in table:
        if cairo:
            lines.append("#if SCM_HAS_CAIRO")
        lines.append("    " + row + ",")
        if cairo:
            lines.append("#endif")
    lines.append("};")
    with open(out, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
