# The README's C example ("The API in short") as a C file, for make
# check-install: its preprocessor lines first, then its statements as the
# body of readme_example(scene_pixels, tmpl_pixels), which
# readme_example_main.c calls. Usage: awk -f readme_example.awk README.md
/^## The API in short/ { section = 1; next }
section && /^## / { exit }
section && !inside && /^```c$/ { inside = 1; next }
inside && /^```$/ { exit }
inside && /^#/ { print; next }
inside { body = body $0 "\n" }
END {
    if (body == "") { print "readme_example.awk: no C block under \"## The API in short\"" > "/dev/stderr"; exit 1 }
    print "void readme_example(const uint8_t *scene_pixels, const uint8_t *tmpl_pixels);"
    print "void readme_example(const uint8_t *scene_pixels, const uint8_t *tmpl_pixels) {"
    printf "%s", body
    print "}"
}
