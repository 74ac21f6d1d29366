/* a stand-in: the bindings pass cairo_t only as an opaque pointer */
typedef struct _cairo cairo_t;
