# a mapping without the case sections
# expect: none of the sections vehicle, bridge and analysis is there (found services, volumes)
services: {web: {image: nginx}}
volumes: {}
