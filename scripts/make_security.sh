#!/usr/bin/env bash
# Makes a working DDS Security set for tactex with openssl only.
#
#   scripts/make_security.sh OUT NAME[:ROLE]...
#
# OUT/ca/ holds the identity CA and the permissions CA (made on the first
# run, reused after: run again with new names to add participants). Each NAME
# gets OUT/NAME/ with everything that participant passes as `--security
# OUT/NAME`: identity_ca.pem, permissions_ca.pem, cert.pem (subject
# CN=NAME,O=tactex), key.pem, governance.p7s and permissions.p7s (both signed
# by the permissions CA, S/MIME). ROLE is service, client or observer; without
# it, names starting with "service" are services, with "observer" observers,
# the rest clients.
#   service:  reads goal and command topics, writes status, progress, cloud,
#             events, result and the announcements (tactex/services)
#   client:   the reverse
#   observer: reads the announcements only (what `tactex list` needs)
# The governance protects discovery and liveliness and encrypts every topic's
# data; unauthenticated participants are refused. Keys are P-256 (ECDSA).
set -euo pipefail

if [ "$#" -lt 2 ]; then
  echo "usage: $0 OUT NAME[:ROLE]... (ROLE: service, client, observer)" >&2
  exit 2
fi
out=$1
shift
command -v openssl > /dev/null || { echo "make_security: openssl not found (scripts/install_deps.sh)" >&2; exit 1; }
mkdir -p "$out/ca"
chmod 700 "$out/ca"
ca=$out/ca
days=3650
not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

make_ca() {  # name file-stem
  if [ ! -f "$ca/$2.pem" ]; then
    openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$ca/$2_key.pem" 2> /dev/null
    openssl req -x509 -new -key "$ca/$2_key.pem" -sha256 -days "$days" -subj "/O=tactex/CN=$1" \
      -addext "basicConstraints=critical,CA:TRUE" \
      -out "$ca/$2.pem"
  fi
}
make_ca "tactex identity CA" identity_ca
make_ca "tactex permissions CA" permissions_ca

sign() {  # in.xml out.p7s
  openssl smime -sign -text -in "$1" -out "$2" -signer "$ca/permissions_ca.pem" -inkey "$ca/permissions_ca_key.pem"
}

cat > "$ca/governance.xml" << 'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign "$ca/governance.xml" "$ca/governance.p7s"

topics() {  # the topic names of a role's side, one <topic> each
  for t in "$@"; do printf '            <topic>%s</topic>\n' "$t"; done
}
service_reads=("tactex/*/goal" "tactex/*/command")
service_writes=("tactex/*/status" "tactex/*/progress" "tactex/*/cloud" "tactex/*/events" "tactex/*/result"
                "tactex/services")

for arg in "$@"; do
  name=${arg%%:*}
  role=${arg#*:}
  [ "$role" = "$arg" ] && role=""
  if [ -z "$role" ]; then
    case "$name" in
      service*) role=service ;;
      observer*) role=observer ;;
      *) role=client ;;
    esac
  fi
  case "$role" in service | client | observer) ;; *)
    echo "make_security: role '$role' of '$name' is not one of service, client, observer" >&2
    exit 2 ;;
  esac
  if ! [[ "$name" =~ ^[A-Za-z0-9_.-]{1,63}$ ]]; then
    echo "make_security: name '$name' must be 1..63 characters of [A-Za-z0-9_.-]" >&2
    exit 2
  fi
  dir=$out/$name
  mkdir -p "$dir"
  chmod 700 "$dir"
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem" 2> /dev/null
  openssl req -new -key "$dir/key.pem" -subj "/O=tactex/CN=$name" -out "$dir/cert.csr"
  openssl x509 -req -in "$dir/cert.csr" -CA "$ca/identity_ca.pem" -CAkey "$ca/identity_ca_key.pem" \
    -CAcreateserial -CAserial "$ca/identity_ca.srl" -days "$days" -sha256 -out "$dir/cert.pem" 2> /dev/null
  rm -f "$dir/cert.csr"
  cp "$ca/identity_ca.pem" "$ca/permissions_ca.pem" "$ca/governance.p7s" "$dir/"
  case "$role" in
    service) publish=("${service_writes[@]}"); subscribe=("${service_reads[@]}") ;;
    client) publish=("${service_reads[@]}"); subscribe=("${service_writes[@]}") ;;
    observer) publish=(); subscribe=("tactex/services") ;;
  esac
  {
    cat << EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name,O=tactex</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
EOF
    if [ "${#publish[@]}" -gt 0 ]; then
      echo "        <publish>"
      echo "          <topics>"
      topics "${publish[@]}"
      echo "          </topics>"
      echo "        </publish>"
    fi
    echo "        <subscribe>"
    echo "          <topics>"
    topics "${subscribe[@]}"
    echo "          </topics>"
    echo "        </subscribe>"
    cat << EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } > "$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  chmod 600 "$dir/key.pem"
  echo "$dir ($role)"
done
