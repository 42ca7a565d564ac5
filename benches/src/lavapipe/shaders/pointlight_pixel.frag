layout(location = 2) in vec4 diffuse;
layout(location = 3) in vec4 ambientGlobal;
layout(location = 4) in vec4 ambient;
layout(location = 5) in vec3 normal;
layout(location = 6) in vec3 lightDir;
layout(location = 7) in vec3 halfVector;
layout(location = 8) in float dist;

void main()
{
	vec3 n,halfV,viewV,ldir;
	float NdotL,NdotHV;
	vec4 color = ambientGlobal;
	float att;

	n = normalize(normal);
	NdotL = max(dot(n,normalize(lightDir)),0.0);

	if (NdotL > 0.0) {

		att = 1.0 / (gl.LightSource0.constantAttenuation +
				gl.LightSource0.linearAttenuation * dist +
				gl.LightSource0.quadraticAttenuation * dist * dist);
		color += att * (diffuse * NdotL + ambient);

		halfV = normalize(halfVector);
		NdotHV = max(dot(n,halfV),0.0);
		color += att * gl.FrontMaterial.specular * gl.LightSource0.specular *
						pow(NdotHV,gl.FrontMaterial.shininess);
	}

	FragColor = color;
}
