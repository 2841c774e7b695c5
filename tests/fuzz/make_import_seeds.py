# make_import_seeds.py — wrote the small .glb seeds in corpus/glb and the regression
# inputs of issue 11 in corpus/{gltf,obj,ply} (run once from corpus/glb; the files are
# committed, this records how they were made).
import json, struct, base64, zlib
def glb(js, bin_=b''):
    j=json.dumps(js,separators=(',',':')).encode()
    j+=b' '*((4-len(j)%4)%4)
    out=struct.pack('<II',len(j),0x4E4F534A)+j
    if bin_:
        bin_+=b'\0'*((4-len(bin_)%4)%4)
        out+=struct.pack('<II',len(bin_),0x004E4942)+bin_
    return struct.pack('<III',0x46546C67,2,12+len(out))+out
pos=struct.pack('<9f',0,0,0,1,0,0,0,1,0)
uv=struct.pack('<6f',0,0,1,0,0,1)
idx=struct.pack('<3H',0,1,2)+b'\0\0'
A={"version":"2.0"}
open('triangle.glb','wb').write(glb({"asset":A,"buffers":[{"byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0},pos))
b=pos+uv+idx
open('indexed-uv.glb','wb').write(glb({"asset":A,"buffers":[{"byteLength":len(b)}],"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24},{"buffer":0,"byteOffset":60,"byteLength":6}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"},{"bufferView":2,"componentType":5123,"count":3,"type":"SCALAR"}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"indices":2,"mode":4}]}],"nodes":[{"mesh":0,"translation":[1,2,3],"scale":[2,2,2]}],"scenes":[{"nodes":[0]}]},b))
si=struct.pack('<I',1); sv=struct.pack('<3f',1,0,0)
b=pos+si+sv
open('sparse-strip.glb','wb').write(glb({"asset":A,"buffers":[{"byteLength":len(b)}],"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":4},{"buffer":0,"byteOffset":40,"byteLength":12}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0],"sparse":{"count":1,"indices":{"bufferView":1,"componentType":5125},"values":{"bufferView":2}}}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":5}]}]},b))
def chunk(t,d): return struct.pack('>I',len(d))+t+d+struct.pack('>I',zlib.crc32(t+d)&0xffffffff)
png=b'\x89PNG\r\n\x1a\n'+chunk(b'IHDR',struct.pack('>IIBBBBB',1,1,8,6,0,0,0))+chunk(b'IDAT',zlib.compress(b'\0\xff\x80\x40\xff'))+chunk(b'IEND',b'')
b=pos+uv+png
open('image-view.glb','wb').write(glb({"asset":A,"buffers":[{"byteLength":len(b)}],"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24},{"buffer":0,"byteOffset":60,"byteLength":len(png)}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}],
 "images":[{"bufferView":2,"mimeType":"image/png"}],"textures":[{"source":0}],"materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0},"baseColorFactor":[1,1,1,1]}}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"material":0}]}]},b))
open('outside-buffer.glb','wb').write(glb({"asset":A,"buffers":[{"uri":"../../../../etc/passwd","byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]}))
open('wrapped-index.glb','wb').write(glb({"asset":A,"buffers":[{"byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":4294967296}}]}]},pos))
g=lambda uri: json.dumps({"asset":A,"buffers":[{"uri":uri,"byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]})
open('../gltf/outside-buffer.gltf','w').write(g("../../../../etc/passwd"))
open('../gltf/absolute-buffer.gltf','w').write(g("/etc/passwd"))
open('../gltf/dot-buffer.gltf','w').write(g("."))
open('../gltf/devzero-buffer.gltf','w').write(g("/dev/zero"))
d="data:application/octet-stream;base64,"+base64.b64encode(pos).decode()
open('../gltf/wrapped-position.gltf','w').write(json.dumps({"asset":A,"buffers":[{"uri":d,"byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],"meshes":[{"primitives":[{"attributes":{"POSITION":4294967296}}]}]}))
open('../gltf/wrapped-sparse-offset.gltf','w').write(json.dumps({"asset":A,"buffers":[{"uri":d,"byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","sparse":{"count":1,"indices":{"bufferView":0,"byteOffset":4294967296,"componentType":5125},"values":{"bufferView":0}}}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]}))
trunc=base64.b64encode(png[:40]).decode()
open('../gltf/truncated-png-data-uri.gltf','w').write(json.dumps({"asset":A,"buffers":[{"uri":d,"byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],"images":[{"uri":"data:image/png;base64,"+trunc}],"textures":[{"source":0}],"materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}]}))
open('../gltf/outside-image.gltf','w').write(json.dumps({"asset":A,"buffers":[{"uri":d,"byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],"images":[{"uri":"../../x.png"}],"textures":[{"source":0}],"materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}]}))
T="v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
open('../obj/mtllib-devzero.obj','w').write("mtllib /dev/zero\n"+T)
open('../obj/mtllib-outside.obj','w').write("mtllib ../../../etc/passwd\n"+T)
open('../obj/v-nan.obj','w').write("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
H="ply\nformat ascii 1.0\nelement vertex %s\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
open('../ply/huge-vertex-count.ply','w').write(H%"4294967296"+"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
open('../ply/ascii-nan.ply','w').write(H%"3"+"0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n")
open('../ply/ascii-zz.ply','w').write(H%"3"+"0 0 0\n1 zz 0\n0 1 0\n3 0 1 2\n")
