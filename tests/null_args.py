#!/usr/bin/env python3
"""Writes the cases of tests/test_null_args.c from the public headers.

For every public function and every pointer parameter (the error excepted)
one case calls the function with NULL there and a valid value everywhere
else (the fixture `world` of test_null_args.c). A new function is covered
the day it is declared; a parameter type the script cannot fill stops the
build, naming the function, so nothing is skipped silently.

The second output holds the older-struct-size sweep's cases: for every
parameter that points to a struct starting with struct_size (a *_def,
*_options, report, batch or polyline struct), one case calls the function
with a caller's struct of a size the test chooses, and the struct's sizes
to try: where each member ends (every size an older header's struct can
have had, the structs growing only at their ends).

    null_args.py OUTPUT SIZES_OUTPUT HEADER...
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

# Arguments other than the fixture's, where its values (counts of 0, empty
# names) would make a function refuse the call before it reads the struct
# the sweep varies: by function, then parameter name.
ARGS = {
    "scm_tugger_tug": {"target": "&w->target"},
    "scm_tugger_tug_params": {"n": "1"},
    "scm_instance_tug": {"n": "1"},
    "scm_instance_tug_points": {"n_points": "1"},
}
# Structs whose defaults alone are refused (a tug target has no function to
# evaluate): the fixture's function filling one in.
FILLS = {"scm_tug_target": "fill_target"}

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


def value(fn, ptype, index, inits, defaults, pname=None):
    """The expression for a parameter that is not NULL in this case."""
    if pname is not None and pname in ARGS.get(fn, {}):
        return ARGS[fn][pname]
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


def sized_structs(headers):
    """The structs that start with struct_size: name -> member names."""
    structs = {}
    for path in headers:
        text = re.sub(r"/\*.*?\*/", "", open(path, encoding="utf-8").read(), flags=re.S)
        for name, body in re.findall(r"typedef struct (scm_\w+)\s*\{(.*?)\}\s*\1\s*;", text,
                                     flags=re.S):
            decls = [" ".join(d.split()) for d in body.split(";") if d.strip()]
            if not decls or decls[0] != "size_t struct_size":
                continue
            members = []
            for d in decls:
                fnptr = re.search(r"\(\s*\*\s*(\w+)\s*\)", d)
                if fnptr:
                    members.append(fnptr.group(1))
                    continue
                for part in d.split(","):  # "int width, height"
                    members.append(re.search(r"(\w+)\s*(\[[^\]]*\])*$", part).group(1))
            structs[name] = (members, path.endswith("scm_cairo.h"))
    return structs


def table_lines(lines, opening, table):
    """Appends a C array of the (cairo, row) table's rows, each row that
    needs cairo inside #if SCM_HAS_CAIRO."""
    lines.append(opening)
    for cairo, row in table:
        if cairo:
            lines.append("#if SCM_HAS_CAIRO")
        lines.append("    " + row + ",")
        if cairo:
            lines.append("#endif")
    lines.append("};")


def size_cases(protos, structs, defaults):
    """The sweep's cases and its table, as lines of C."""
    lines, table = [], []
    used = {p.replace("const ", "").rstrip(" *").strip()
            for _, _, params, _ in protos for p, _ in params if p.count("*") == 1}
    for name, (members, cairo) in sorted(structs.items()):
        if name not in used:  # inside another struct only (a gradient in a path)
            continue
        if cairo:
            lines.append("#if SCM_HAS_CAIRO")
        ends = ", ".join("offsetof(%s, %s) + sizeof(((%s *)0)->%s)" % (name, m, name, m)
                         for m in members)
        init = defaults.get(name)
        lines.append("static void fill_%s(void *buf, size_t size)" % name)
        lines.append("{")
        if name in FILLS:
            lines.append("    %s d = %s();" % (name, FILLS[name]))
        elif init:
            lines.append("    %s d = %s();" % (name, init))
        else:
            lines.append("    %s d;" % name)
            lines.append("    memset(&d, 0, sizeof d);")
        lines.append("    memcpy(buf, &d, size < sizeof d ? size : sizeof d);")
        lines.append("}")
        lines.append("static const size_t ends_%s[] = {%s};" % (name, ends))
        if cairo:
            lines.append("#endif")
    for ret, fn, params, cairo in protos:
        for i, (ptype, pname) in enumerate(params):
            base = ptype.replace("const ", "").rstrip(" *").strip()
            if ptype.count("*") != 1 or base not in structs:
                continue
            n = len(table)
            inits, args = [], []
            for j, (qtype, qname) in enumerate(params):
                args.append("(%s)buf" % ptype if j == i else
                            value(fn, qtype, j, inits, defaults, qname))
            body = [x for x in inits if not x.startswith("#define")]
            cleanups = [re.sub(r"#define CLEANUP\d+ ", "", x) for x in inits
                        if x.startswith("#define")]
            call = "%s(%s)" % (fn, ", ".join(args))
            if ret != "scm_status":
                sys.exit("null_args.py: %s takes a %s but returns no status" % (fn, base))
            if cairo:
                lines.append("#if SCM_HAS_CAIRO")
            lines.append("static scm_status size_case_%d(world *w, scm_error *err, void *buf)" % n)
            lines.append("{")
            lines.append("    scm_status st;")
            lines.append("    (void)w;")
            lines += ["    " + x for x in body]
            lines.append("    st = %s;" % call)
            lines += ["    " + x for x in cleanups]
            lines.append("    return st;")
            lines.append("}")
            if cairo:
                lines.append("#endif")
            table.append((cairo, '{"%s", "%s", "%s", sizeof(%s), ends_%s, '
                          'sizeof ends_%s / sizeof ends_%s[0], fill_%s, %d, size_case_%d}' %
                          (fn, pname, base, base, base, base, base, base,
                           int(not ptype.startswith("const ")), n)))
    lines.append("")
    table_lines(lines, "static const size_case size_cases[] = {", table)
    return lines


def main():
    out, sizes_out, headers = sys.argv[1], sys.argv[2], sys.argv[3:]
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
    table_lines(lines, "static const null_case null_cases[] = {", table)
    with open(out, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    sizes = ["/* Generated by tests/null_args.py from the public headers: do not edit. */", ""]
    sizes += size_cases(protos, sized_structs(headers), defaults)
    with open(sizes_out, "w", encoding="utf-8") as f:
        f.write("\n".join(sizes) + "\n")


if __name__ == "__main__":
    main()
