#!/usr/bin/env bash
# Generates the style_*.h headers that Debian's libliggghts-dev does not ship,
# the same way LIGGGHTS' src/Make.sh does ('sh Make.sh style'): each lists the
# headers that contain a style macro.  The project's own headers (src_ext/liggghts/)
# are included too, exactly as if they had been dropped into a LIGGGHTS src/.
# usage: gen_styles.sh LIGGGHTS_INCLUDE_DIR PROJECT_SRC_DIR OUT_DIR
set -euo pipefail
inc=$1; src=$2; out=$3
mkdir -p "$out"
style() {  # search-string header-prefix style-name
  local search=$1 prefix=$2 name=$3 tmp="$out/style_$3.h.tmp" f
  : > "$tmp"
  for f in $(grep -sl -- "$search" "$inc"/"$prefix"*.h "$src"/"$prefix"*.h | sort -u); do
    case $(basename "$f") in style_*) continue ;; esac
    echo "#include \"$(basename "$f")\"" >> "$tmp"
  done
  if [ -f "$out/style_$name.h" ] && cmp -s "$tmp" "$out/style_$name.h"; then rm -f "$tmp"
  else mv "$tmp" "$out/style_$name.h"; fi
}
style ANGLE_CLASS             angle_              angle
style ATOM_CLASS              atom_vec_           atom
style BODY_CLASS              body_               body
style BOND_CLASS              bond_               bond
style COMMAND_CLASS           ""                  command
style COMPUTE_CLASS           compute_            compute
style DIHEDRAL_CLASS          dihedral_           dihedral
style DUMP_CLASS              dump_               dump
style FIX_CLASS               fix_                fix
style IMPROPER_CLASS          improper_           improper
style INTEGRATE_CLASS         ""                  integrate
style KSPACE_CLASS            ""                  kspace
style MINIMIZE_CLASS          min_                minimize
style PAIR_CLASS              pair_               pair
style SURFACE_MODEL           surface_model_      surface_model
style NORMAL_MODEL            normal_model_       normal_model
style TANGENTIAL_MODEL        tangential_model_   tangential_model
style COHESION_MODEL          cohesion_model_     cohesion_model
style ROLLING_MODEL           rolling_model_      rolling_model
style READER_CLASS            reader_             reader
style REGION_CLASS            region_             region
style CFD_DATACOUPLING_CLASS  cfd_datacoupling_   cfd_datacoupling
style CFD_REGIONMODEL_CLASS   cfd_regionmodel_    cfd_regionmodel
style LB_CLASS                ""                  lb
style SPH_KERNEL_CLASS        sph_kernel_         sph_kernel
style MESHMODULE_CLASS        mesh_module_        mesh_module
style MESHMOVER_CLASS         mesh_mover_         mesh_mover
# the model whitelist of 'Make.sh models': none, the variants are registered at run time
[ -f "$out/style_contact_model.h" ] || : > "$out/style_contact_model.h"
