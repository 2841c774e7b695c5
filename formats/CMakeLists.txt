# formats/: the .fur container (spec, reader, writer); libc only. Arrives with the bake issue.
